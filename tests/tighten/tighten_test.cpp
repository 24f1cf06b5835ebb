// Tightening: what holds on every net (no penetration, clearance, length never grows, edges
// between fixed knots no longer than the exact geodesic), the analytic case of great circles
// that must not move, and a rope far thinner than the mesh. That every written net is balanced
// and passes `validate` is the corpus tier's (tests/corpus/).
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <string>

#include "backends/cgal/cgal_backend.h"
#include "report/great_circles.h"
#include "ropenet/core/signed_distance.h"
#include "ropenet/core/errors.h"
#include "ropenet/pipeline.h"
#include "ropenet/report/result_io.h"
#include "ropenet/report/validate.h"
#include "ropenet/core/work_meter.h"
#include "ropenet/tighten/tighten.h"
#include "support/test_support.h"

namespace ropenet {
namespace {

RopeGraph selected_net(const std::string& shape, TriMesh& mesh) {
  RunOptions opt;
  opt.stop_after = Stage::kSelect;
  const RunResult r = run_pipeline(load_input("shape:" + shape), "shape:" + shape, opt);
  mesh = r.intake.surface;
  return *r.net;
}

void expect_clear_of_the_object(const TriMesh& mesh, const RopeGraph& g, double radius) {
  const SurfaceDistance dist(mesh);
  for (const RopeEdge& e : g.edges) {
    for (const Vec3& p : e.polyline) EXPECT_GE(dist.query(p).signed_distance, radius * (1 - 1e-6) - 1e-9);
    for (size_t i = 1; i < e.polyline.size(); ++i)
      EXPECT_FALSE(dist.tree().first_intersection(e.polyline[i - 1], e.polyline[i]).has_value());
  }
}

TEST(Tighten, TwoGreatCirclesStayWhereTheyAre) {
  const RunResult r = testing::great_circle_result();
  TightenOptions opt;
  opt.rope_radius = 0.005;
  const TightenResult t = tighten_net(r.intake.surface, *r.net, opt);
  EXPECT_TRUE(t.stats.converged) << t.stats.max_residual;
  EXPECT_TRUE(t.stats.layout_kept);
  for (int k = 0; k < 2; ++k) EXPECT_LT((t.graph.nodes[k] - r.net->nodes[k]).norm(), 0.01);
  // Lifted to radius 0.5 + r the two circles keep their length 2 · 2π(0.5 + r), within 1%.
  const double circles = 2 * 2 * M_PI * (0.5 + opt.rope_radius);
  EXPECT_NEAR(t.stats.length_after, circles, 0.01 * circles);
  expect_clear_of_the_object(r.intake.surface, t.graph, opt.rope_radius);
}

TEST(Tighten, NeverPenetratesAndNeverLengthens) {
  for (const char* shape : {"capsule", "table", "mug"}) {
    SCOPED_TRACE(shape);
    TriMesh mesh;
    const RopeGraph net = selected_net(shape, mesh);
    TightenOptions opt;
    opt.max_rounds = 20;  // the properties hold after every move; no need to converge
    const TightenResult t = tighten_net(mesh, net, opt);
    EXPECT_LE(t.stats.length_after, t.stats.length_before + 1e-9);
    EXPECT_EQ(t.graph.num_nodes(), net.num_nodes());
    EXPECT_EQ(t.graph.num_edges(), net.num_edges());
    for (int e = 0; e < net.num_edges(); ++e) EXPECT_EQ(t.graph.edges[e].ends, net.edges[e].ends);
    expect_clear_of_the_object(mesh, t.graph, opt.rope_radius);
  }
}

TEST(Tighten, EdgesBetweenFixedKnotsAreNoLongerThanTheExactGeodesic) {
  TriMesh mesh;
  const RopeGraph net = selected_net("capsule", mesh);
  TightenOptions opt;
  // A thin rope (1 mm on the 1 m capsule), close to the surface's own geodesics; a rope of
  // radius 0 would have every chord touch the surface.
  opt.rope_radius = 1e-3;
  opt.friction = 0;
  opt.move_knots = false;
  const TightenResult t = tighten_net(mesh, net, opt);
  const double spacing = mean_edge_length(mesh);
  // Every third edge: an exact geodesic query builds CGAL's whole sequence tree.
  for (int e = 0; e < t.graph.num_edges(); e += 3) {
    const RopeEdge& edge = t.graph.edges[e];
    if (edge.ends[0] == edge.ends[1]) continue;  // a closed loop edge has no single geodesic
    const double exact = cgal::exact_geodesic_distances(mesh, t.graph.nodes[edge.ends[0]],
                                                        {t.graph.nodes[edge.ends[1]]})[0];
    EXPECT_LE(polyline_length(edge.polyline), exact * 1.01 + 0.1 * spacing) << "edge " << e;
  }
}

TEST(Tighten, PipelineWritesOnlyBalancedNets) {
  RunOptions opt;
  opt.stop_after = Stage::kTighten;
  // The sphere's net (three great circles and their curves) balances.
  const RunResult r = run_pipeline(load_input("shape:sphere"), "shape:sphere", opt);
  ASSERT_TRUE(r.tightening.has_value());
  EXPECT_TRUE(r.tightening->converged);
  EXPECT_TRUE(r.tightening->layout_kept);
  EXPECT_LE(r.tightening->max_residual, 0.02);
}

// An hourglass, smooth all over: a surface of revolution about z whose radius is
// 0.275 + 0.075 cos 2πz for z in [0, 1] (0.35 at the ends, narrowest, 0.2, at z = 0.5), closed by
// half-spheres of radius 0.35 (the radius' slope is 0 where they meet it). Sharp rims would test
// the rims, not the neck.
double hourglass_radius(double z) { return 0.275 + 0.075 * std::cos(2 * M_PI * z); }
constexpr double kCap = 0.35;

// The meridian from the bottom pole to the top pole as (radius, z), poles excluded.
std::vector<std::pair<double, double>> hourglass_meridian(int cap_rings, int neck_rings) {
  std::vector<std::pair<double, double>> m;
  for (int j = 1; j < cap_rings; ++j) {  // bottom half-sphere, from its pole up to its equator
    const double a = 0.5 * M_PI * j / cap_rings;
    m.push_back({kCap * std::sin(a), -kCap * std::cos(a)});
  }
  for (int j = 0; j <= neck_rings; ++j) {
    const double z = double(j) / neck_rings;
    m.push_back({hourglass_radius(z), z});
  }
  for (int j = cap_rings - 1; j >= 1; --j) {
    const double a = 0.5 * M_PI * j / cap_rings;
    m.push_back({kCap * std::sin(a), 1 + kCap * std::cos(a)});
  }
  return m;
}

TriMesh hourglass(int around = 160) {
  const auto meridian = hourglass_meridian(40, 120);
  const int rings = static_cast<int>(meridian.size());
  TriMesh m;
  m.V.resize(around * rings + 2, 3);
  for (int j = 0; j < rings; ++j)
    for (int i = 0; i < around; ++i) {
      const double a = 2 * M_PI * i / around;
      m.V.row(j * around + i) << meridian[j].first * std::cos(a), meridian[j].first * std::sin(a), meridian[j].second;
    }
  const int bottom = around * rings, top = bottom + 1;
  m.V.row(bottom) << 0, 0, -kCap;
  m.V.row(top) << 0, 0, 1 + kCap;
  std::vector<std::array<int, 3>> faces;
  for (int j = 0; j + 1 < rings; ++j)
    for (int i = 0; i < around; ++i) {
      const int a = j * around + i, b = j * around + (i + 1) % around;
      faces.push_back({a, b, b + around});
      faces.push_back({a, b + around, a + around});
    }
  const int last = (rings - 1) * around;
  for (int i = 0; i < around; ++i) {
    faces.push_back({bottom, (i + 1) % around, i});
    faces.push_back({top, last + i, last + (i + 1) % around});
  }
  m.F.resize(static_cast<int>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f) m.F.row(f) << faces[f][0], faces[f][1], faces[f][2];
  return m;
}

// A basket on each end of the hourglass, tied to a loop round its neck: four knots on the neck
// loop at z = z0, and from each a rope up over the top to a knot at the top pole and one down
// to a knot at the bottom pole (an octahedron's net: 6 knots, 12 ropes). Each basket holds its
// end, so nothing can slide off; the net is not held by symmetry alone (a single loop over both
// ends would slide off an end).
RopeGraph hourglass_baskets(double z0, double lift) {
  RopeGraph net;
  const double r0 = hourglass_radius(z0) + lift;
  for (int k = 0; k < 4; ++k) net.nodes.push_back(Vec3(r0 * std::cos(k * M_PI / 2), r0 * std::sin(k * M_PI / 2), z0));
  const int top = 4, bottom = 5;
  net.nodes.push_back(Vec3(0, 0, 1 + kCap + lift));
  net.nodes.push_back(Vec3(0, 0, -kCap - lift));
  const auto meridian = hourglass_meridian(40, 120);
  for (int k = 0; k < 4; ++k) {  // edges 3k (neck arc to the next knot), 3k + 1 (up), 3k + 2 (down)
    const double a = k * M_PI / 2;
    const auto at = [&](double r, double z) { return Vec3((r + lift) * std::cos(a), (r + lift) * std::sin(a), z); };
    Polyline arc, up = {net.nodes[k]}, down = {net.nodes[k]};
    for (int i = 0; i <= 50; ++i) {
      const double b = a + M_PI / 2 * i / 50;
      arc.push_back(Vec3(r0 * std::cos(b), r0 * std::sin(b), z0));
    }
    arc.back() = net.nodes[(k + 1) % 4];
    for (const auto& [r, z] : meridian)
      if (z > z0 + 1e-9) up.push_back(at(r, z + (z > 1 ? lift * (z - 1) / kCap : 0)));
    up.push_back(net.nodes[top]);
    for (auto it = meridian.rbegin(); it != meridian.rend(); ++it)
      if (it->second < z0 - 1e-9) down.push_back(at(it->first, it->second + (it->second < 0 ? lift * it->second / kCap : 0)));
    down.push_back(net.nodes[bottom]);
    net.edges.push_back({{k, (k + 1) % 4}, arc, EdgeKind::kKeyLoop});
    net.edges.push_back({{k, top}, up, EdgeKind::kKeyLoop});
    net.edges.push_back({{k, bottom}, down, EdgeKind::kKeyLoop});
  }
  // Counter-clockwise seen from outside: at a neck knot the arc on (+angle), up, the arc back,
  // down; round the top pole by increasing angle, round the bottom pole by decreasing.
  for (int k = 0; k < 4; ++k) {
    const int before = 3 * ((k + 3) % 4);
    net.rotation.push_back({HalfEdgeRef{3 * k, 0}, HalfEdgeRef{3 * k + 1, 0}, HalfEdgeRef{before, 1}, HalfEdgeRef{3 * k + 2, 0}});
  }
  net.rotation.push_back({HalfEdgeRef{1, 1}, HalfEdgeRef{4, 1}, HalfEdgeRef{7, 1}, HalfEdgeRef{10, 1}});
  net.rotation.push_back({HalfEdgeRef{2, 1}, HalfEdgeRef{11, 1}, HalfEdgeRef{8, 1}, HalfEdgeRef{5, 1}});
  return net;
}

TEST(Tighten, ALoopRoundANeckMovesToItsNarrowestSection) {
  // The neck loop starts at z = 0.65, above the waist (z = 0.5, radius 0.2): it can only get
  // shorter by carrying its knots down to the waist, and the baskets pull them evenly up and
  // down only there.
  const TriMesh mesh = hourglass();
  const RopeGraph net = hourglass_baskets(0.65, 0.006);
  TightenOptions opt;
  opt.friction = 0;
  opt.tension_ratio = 1;  // one tension: the paper's balance
  const TightenResult t = tighten_net(mesh, net, opt);
  EXPECT_TRUE(t.stats.converged) << t.stats.max_residual << " after " << t.stats.rounds << " rounds, "
                                 << t.stats.knot_moves << " moves, " << t.stats.rejected_moves << " refused";
  EXPECT_TRUE(t.stats.layout_kept);
  EXPECT_LE(t.stats.length_after, t.stats.length_before);
  double neck = 0;
  for (int k = 0; k < 4; ++k) {
    std::printf("knot %d z %.4f\n", k, t.graph.nodes[k].z());
    EXPECT_NEAR(t.graph.nodes[k].z(), 0.5, 0.02) << "knot " << k;
    for (const Vec3& p : t.graph.edges[3 * k].polyline) EXPECT_NEAR(p.z(), 0.5, 0.02);
    neck += polyline_length(t.graph.edges[3 * k].polyline);
  }
  // Round the waist: the circle of radius 0.2 + r, a little longer where the baskets lift the
  // knots off it (each pulled out by its two ropes over the rims).
  const double waist = 2 * M_PI * (0.2 + opt.rope_radius);
  EXPECT_GE(neck, waist - 0.01);
  EXPECT_LE(neck, waist + 0.04);
  expect_clear_of_the_object(mesh, t.graph, opt.rope_radius);
}

// A work budget (surface queries) ends the knot moves and the whole-net steps where it is
// spent, the same way every time: the neck loop does not reach the waist on a small budget,
// the net is judged as it stands (clear of the object, no longer), and a budget that is never
// reached changes nothing.
TEST(Tighten, AWorkBudgetEndsTheMovesWhereItIsSpent) {
  const TriMesh mesh = hourglass();
  const RopeGraph net = hourglass_baskets(0.65, 0.006);
  TightenOptions opt;
  opt.friction = 0;
  opt.tension_ratio = 1;
  const TightenResult free = tighten_net(mesh, net, opt);
  ASSERT_TRUE(free.stats.converged);
  EXPECT_FALSE(free.stats.work_ended);
  const long long before = surface_queries_made();
  tighten_net(mesh, net, opt);  // counted: the work a whole tightening makes
  const long long used = surface_queries_made() - before;
  opt.max_work = 10 * used;  // never reached
  const TightenResult roomy = tighten_net(mesh, net, opt);
  EXPECT_FALSE(roomy.stats.work_ended);
  EXPECT_EQ(roomy.graph.nodes, free.graph.nodes);
  opt.max_work = used / 20;
  std::array<TightenResult, 2> short_of_work = {tighten_net(mesh, net, opt), tighten_net(mesh, net, opt)};
  for (const TightenResult& t : short_of_work) {
    EXPECT_TRUE(t.stats.work_ended);
    EXPECT_LT(t.stats.rounds, free.stats.rounds);
    EXPECT_FALSE(t.stats.converged);
    EXPECT_LE(t.stats.length_after, t.stats.length_before);
    expect_clear_of_the_object(mesh, t.graph, opt.rope_radius);
  }
  EXPECT_EQ(short_of_work[0].graph.nodes, short_of_work[1].graph.nodes);  // deterministic
}

TEST(Tighten, TheWholeNetStepsAloneCarryANeckLoopDownTillFrictionHoldsIt) {
  // As above, with no knot moves: every rope point and knot moved at once (joint_settle.h), a
  // knot or a rope point staying where friction holds it (the baskets' poles, on their caps,
  // would slide off without it: the net's length has a saddle there, not a minimum). The neck
  // loop slides down the neck towards the waist until friction (½ μ) holds it on the slope.
  const TriMesh mesh = hourglass();
  const double z0 = 0.65;
  const RopeGraph net = hourglass_baskets(z0, 0.006);
  TightenOptions opt;
  opt.friction = 0.3;
  opt.tension_ratio = 1;
  opt.max_rounds = 0;
  opt.joint_steps = 200;
  const TightenResult t = tighten_net(mesh, net, opt);
  EXPECT_GT(t.stats.joint_steps, 0);
  EXPECT_TRUE(t.stats.converged) << t.stats.max_residual << " after " << t.stats.joint_steps << " steps";
  EXPECT_TRUE(t.stats.holds_at_one_tension) << t.stats.max_one_tension_friction_held;
  EXPECT_TRUE(t.stats.layout_kept);
  EXPECT_LE(t.stats.length_after, t.stats.length_before);
  double neck = 0;
  for (int k = 0; k < 4; ++k) {
    EXPECT_LT(t.graph.nodes[k].z(), z0 - 0.01) << "knot " << k;
    EXPECT_GT(t.graph.nodes[k].z(), 0.48) << "knot " << k;
    neck += polyline_length(t.graph.edges[3 * k].polyline);
  }
  EXPECT_GE(neck, 2 * M_PI * (0.2 + opt.rope_radius) - 0.01);  // not through the waist
  EXPECT_LT(neck, 2 * M_PI * (hourglass_radius(z0) + opt.rope_radius));
  expect_clear_of_the_object(mesh, t.graph, opt.rope_radius);
}

TEST(Tighten, ARopeFarThinnerThanTheMeshStillTightens) {
  // A 0.1 mm rope on the built-in dumbbell is 1/400 of its triangles: drawn at its radius, every
  // dragged rope's chords cut the surface between their points, no knot could move and the net
  // stopped at a residual of 0.10. The centre line keeps at least a fifth of the mean edge.
  RunOptions opt;
  opt.stop_after = Stage::kTighten;
  opt.rope_diameter_mm = 0.1;
  const RunResult r = run_pipeline(load_input("shape:dumbbell"), "shape:dumbbell", opt);
  const double clearance = rope_clearance_unit(r.intake, opt);
  EXPECT_GT(clearance, 10 * rope_radius_unit(r.intake, opt));
  EXPECT_NEAR(clearance, kClearanceFloor * mean_edge_length(r.intake.surface), 1e-12);
  ASSERT_TRUE(r.tightening.has_value());
  EXPECT_TRUE(r.tightening->converged);
  EXPECT_TRUE(r.tightening->layout_kept);
  EXPECT_LE(r.tightening->max_residual, 0.02);
  EXPECT_EQ(*r.metrics.max_penetration_unit, 0.0);
  const std::string dir = testing::scratch_dir("tighten") + "/thin";
  write_result_folder(r, dir);
  // Every check passes but the one-tension rule, which agrees with the run's own verdict.
  testing::expect_valid_but_for_one_tension(validate_result(load_result_folder(dir)), r.tightening->holds_at_one_tension);
}

}  // namespace
}  // namespace ropenet
