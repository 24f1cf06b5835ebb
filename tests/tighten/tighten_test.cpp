// Tightening: what holds on every net (no penetration, clearance, length never grows, edges
// between fixed knots no longer than the exact geodesic), the analytic case of great circles
// that must not move, and balanced nets that pass `validate`. (Balance is not reached on every
// net yet: see docs/design-notes.md, "Tighten".)
#include <gtest/gtest.h>

#include <cmath>

#include "backends/cgal/cgal_backend.h"
#include "report/great_circles.h"
#include "ropenet/core/signed_distance.h"
#include "ropenet/pipeline.h"
#include "ropenet/report/result_io.h"
#include "ropenet/report/validate.h"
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

// An hourglass: a surface of revolution about z, radius 0.2 + 0.6 (z − 0.5)² for z in [0, 1]
// (narrowest, 0.2, at z = 0.5), closed by flat discs.
double hourglass_radius(double z) { return 0.2 + 0.6 * (z - 0.5) * (z - 0.5); }

TriMesh hourglass(int around = 160, int along = 160) {
  TriMesh m;
  m.V.resize(around * (along + 1) + 2, 3);
  for (int j = 0; j <= along; ++j)
    for (int i = 0; i < around; ++i) {
      const double z = double(j) / along, a = 2 * M_PI * i / around;
      m.V.row(j * around + i) << hourglass_radius(z) * std::cos(a), hourglass_radius(z) * std::sin(a), z;
    }
  const int bottom = around * (along + 1), top = bottom + 1;
  m.V.row(bottom) << 0, 0, 0;
  m.V.row(top) << 0, 0, 1;
  std::vector<std::array<int, 3>> faces;
  for (int j = 0; j < along; ++j)
    for (int i = 0; i < around; ++i) {
      const int a = j * around + i, b = j * around + (i + 1) % around;
      faces.push_back({a, b, b + around});
      faces.push_back({a, b + around, a + around});
    }
  for (int i = 0; i < around; ++i) {
    faces.push_back({bottom, (i + 1) % around, i});
    faces.push_back({top, along * around + i, along * around + (i + 1) % around});
  }
  m.F.resize(static_cast<int>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f) m.F.row(f) << faces[f][0], faces[f][1], faces[f][2];
  return m;
}

TEST(Tighten, ALoopRoundANeckMovesToItsNarrowestSection) {
  // One knot on the side, at z = 0.65: a loop round the neck through it (edge 0) and a loop
  // over the ends through it (edge 1), crossing there. The neck loop can only get shorter by
  // carrying the knot down to the waist, and must stay round it.
  const TriMesh mesh = hourglass();
  const double z0 = 0.65, lift = 0.006;
  RopeGraph net;
  net.nodes = {Vec3(hourglass_radius(z0) + lift, 0, z0)};
  Polyline neck, over = {net.nodes[0]};
  for (int i = 0; i <= 200; ++i) {
    const double a = 2 * M_PI * i / 200, r = hourglass_radius(z0) + lift;
    neck.push_back(Vec3(r * std::cos(a), r * std::sin(a), z0));
  }
  // Up the +x side, across the top, down the −x side, across the bottom, up to the knot.
  for (double z = z0 + 0.01; z < 1; z += 0.01) over.push_back(Vec3(hourglass_radius(z) + lift, 0, z));
  for (double x = 0.35; x > -0.35; x -= 0.02) over.push_back(Vec3(x, 0, 1 + lift));
  for (double z = 1; z > 0; z -= 0.01) over.push_back(Vec3(-hourglass_radius(z) - lift, 0, z));
  for (double x = -0.35; x < 0.35; x += 0.02) over.push_back(Vec3(x, 0, -lift));
  for (double z = 0.01; z < z0 - 0.005; z += 0.01) over.push_back(Vec3(hourglass_radius(z) + lift, 0, z));
  over.push_back(net.nodes[0]);
  net.edges.push_back({{0, 0}, neck, EdgeKind::kKeyLoop});
  net.edges.push_back({{0, 0}, over, EdgeKind::kKeyLoop});
  // Seen from +x (y to the right, z up): neck leaves along +y, over along +z, then −y, −z.
  net.rotation = {{HalfEdgeRef{0, 0}, HalfEdgeRef{1, 0}, HalfEdgeRef{0, 1}, HalfEdgeRef{1, 1}}};
  TightenOptions opt;
  opt.friction = 0;
  opt.tension_ratio = 1;  // one tension: the paper's balance, which holds here
  const TightenResult t = tighten_net(mesh, net, opt);
  EXPECT_TRUE(t.stats.converged) << t.stats.max_residual << " after " << t.stats.rounds << " rounds, "
                                 << t.stats.knot_moves << " moves, " << t.stats.rejected_moves << " refused";
  EXPECT_TRUE(t.stats.layout_kept);
  EXPECT_NEAR(t.graph.nodes[0].z(), 0.5, 0.02);
  // Round the waist: the circle of radius 0.2 + r.
  EXPECT_NEAR(polyline_length(t.graph.edges[0].polyline), 2 * M_PI * (0.2 + opt.rope_radius), 0.02);
  expect_clear_of_the_object(mesh, t.graph, opt.rope_radius);
}

// The objects whose nets balance today (docs/benchmarks.md lists the others and why not).
TEST(Tighten, BalancedNetsPassValidate) {
  const std::vector<std::string> inputs = {"shape:sphere", "shape:torus", "shape:capsule", "shape:dumbbell", "shape:cube",
                                           "shape:mug", testing::mesh_path("cube.obj"), testing::mesh_path("spot.obj"),
                                           testing::mesh_path("torus.obj"),
                                           // Touching knots, judged as one by the stage and by validate:
                                           testing::mesh_path("hammer.obj")};
  for (const std::string& input : inputs) {
    SCOPED_TRACE(input);
    RunOptions opt;
    opt.stop_after = Stage::kTighten;
    const RunResult r = run_pipeline(load_input(input), input, opt);
    ASSERT_TRUE(r.tightening.has_value());
    EXPECT_LE(r.tightening->length_after, r.tightening->length_before);
    EXPECT_GE(r.tightening->min_evenness, r.tightening->tension_ratio);
    ASSERT_TRUE(r.metrics.max_penetration_unit.has_value());
    EXPECT_EQ(*r.metrics.max_penetration_unit, 0.0);
    const std::string dir = testing::scratch_dir("tighten") + "/net";
    write_result_folder(r, dir);
    const ValidationReport report = validate_result(load_result_folder(dir));
    EXPECT_TRUE(report.ok()) << report.text();
  }
}

}  // namespace
}  // namespace ropenet
