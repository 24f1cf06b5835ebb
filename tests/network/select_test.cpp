// The rope graph from the 0/1 program: every constraint of eqs. (3)–(9) holds on the solution
// (that every written net is valid is the corpus tier's), cuts reconnect a disconnected choice, caps give degree 4, and the
// same input gives the same graph.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "network/detail/curve_network.h"
#include "network/detail/digons.h"
#include "ropenet/core/errors.h"
#include "ropenet/core/knot_geometry.h"
#include "report/great_circles.h"
#include "ropenet/pipeline.h"
#include "ropenet/report/result_io.h"
#include "ropenet/report/validate.h"
#include "support/test_support.h"

namespace ropenet {
namespace {

using network_detail::CurveNetwork;

struct Selected {
  TriMesh mesh;
  KeyLoopsResult loops;
  TraceResult trace;
  SelectResult sel;
};

Selected select_on(const std::string& input, const SelectOptions& opt = {}, const std::vector<KeyLoop>* loops = nullptr) {
  Selected s;
  s.mesh = compute_intake(load_input(input)).surface;
  if (loops) s.loops.loops = *loops;
  else s.loops = compute_key_loops(s.mesh);
  const CrossField field = compute_cross_field(s.mesh, s.loops.loops);
  s.trace = trace_assistant_curves(s.mesh, s.loops.loops, field);
  s.sel = select_rope_net(s.mesh, s.loops.loops, s.trace, opt);
  return s;
}

bool relaxed(const SelectStats& st, const std::string& what) {
  for (const auto& r : st.relaxations)
    if (r.find(what) != std::string::npos) return true;
  return false;
}

// Every constraint of eqs. (3)–(9) on the chosen curves, checked against the network.
void expect_constraints_hold(const Selected& s, const SelectOptions& opt) {
  const CurveNetwork net = network_detail::build_curve_network(s.mesh, s.loops.loops, s.trace, opt.port_stride,
                                                               s.sel.active_loops);
  const std::set<int> chosen_trace(s.sel.selected.begin(), s.sel.selected.end());
  std::vector<char> chosen(net.candidates.size(), 0);
  int found = 0;
  for (size_t c = 0; c < net.candidates.size(); ++c)
    if (chosen_trace.count(net.candidates[c].trace_index)) chosen[c] = 1, ++found;
  ASSERT_EQ(found, static_cast<int>(s.sel.selected.size()));  // (3): whole curves only
  // (5), (6): per loop node and side.
  std::map<int, std::map<int, int>> ends;  // node → side → chosen ends
  for (size_t c = 0; c < net.candidates.size(); ++c)
    if (chosen[c]) {
      ++ends[net.candidates[c].start_node][net.candidates[c].start_side];
      ++ends[net.candidates[c].end_node][net.candidates[c].end_side];
    }
  std::map<int, int> ending_total;
  for (const auto& [node, sides] : ends) {
    const int loop = net.nodes[node].loop[0];
    const int plus = sides.count(1) ? sides.at(1) : 0, minus = sides.count(-1) ? sides.at(-1) : 0;
    if (net.ending_side[loop] == 0) {
      EXPECT_EQ(plus, minus) << "eq. (5) at node " << node;
      EXPECT_LE(plus, 1) << "eq. (5) at node " << node;
    } else {
      EXPECT_LE(plus + minus, 1) << "eq. (6) at node " << node;
      ending_total[loop] += plus + minus;
    }
  }
  // (7): 2k curves reach each ending loop.
  const int k1 = relaxed(s.sel.stats, "k1 = 1") ? 1 : opt.k1;
  for (const auto& [loop, total] : ending_total) {
    EXPECT_EQ(total % 2, 0) << "eq. (7) on loop " << loop;
    EXPECT_GE(total, 2 * k1);
    EXPECT_LE(total, 2 * opt.k2);
  }
  // (8): no two chosen curves cross at less than θ.
  if (!relaxed(s.sel.stats, "angle"))
    for (const auto& x : net.crossings)
      if (chosen[x.curve[0]] && chosen[x.curve[1]]) EXPECT_GE(x.angle, opt.min_angle - 1e-12) << "eq. (8)";
  // The knot rules: the knots the program forms (loop crossings, loop nodes a curve ends at,
  // crossings of two chosen curves) two knot sizes apart where nothing of the object is between
  // them; no such knot of the graph whose ropes leave a gap over π − margin.
  std::vector<Vec3> formed;
  for (const auto& n : net.nodes)
    if (n.kind == network_detail::NodeKind::kLoopCrossing) formed.push_back(n.position);
  for (const auto& [node, sides] : ends) formed.push_back(net.nodes[node].position);
  for (const auto& x : net.crossings)
    if (chosen[x.curve[0]] && chosen[x.curve[1]]) formed.push_back(net.nodes[x.node].position);
  const RopeGraph& g = s.sel.graph;
  const TriangleTree tree(s.mesh);
  const auto body = [&](const Vec3& p) { return Vec3(p + 0.5 * opt.knot_size * outward_normal(tree, p, 2e-3)); };
  for (size_t i = 0; i < formed.size(); ++i)
    for (size_t j = i + 1; j < formed.size(); ++j)
      if (!tree.first_intersection(body(formed[i]), body(formed[j])))
        EXPECT_GE((formed[i] - formed[j]).norm(), 2 * opt.knot_size) << "knots " << i << ", " << j << " crowded";
  const auto incident = incident_halfedges(g);
  for (int k = 0; k < g.num_nodes(); ++k) {
    std::vector<Vec3> directions;
    bool cap_knot = true;
    for (const HalfEdgeRef& h : incident[k]) {
      directions.push_back(halfedge_direction(g, h, opt.knot_size));
      cap_knot = cap_knot && g.edges[h.edge].kind == EdgeKind::kEnding;
    }
    // Knots where the program's nodes are (not a cap's own, nor two merged by the clean-up of
    // digons whose ropes fall together).
    const bool formed_here = std::any_of(formed.begin(), formed.end(), [&](const Vec3& p) { return (p - g.nodes[k]).norm() < 1e-9; });
    if (!cap_knot && formed_here)
      EXPECT_LE(largest_angular_gap(directions, outward_normal(tree, g.nodes[k], 2e-3)), M_PI - opt.knot_gap_margin)
          << "knot " << k << " pulls one way" << [&] {
               std::string kinds;
               for (const HalfEdgeRef& h : incident[k]) kinds += std::string(" ") + edge_kind_name(g.edges[h.edge].kind);
               return kinds;
             }();
  }
  // (9): at most one chosen curve per cluster of similar curves.
  if (!relaxed(s.sel.stats, "clustering"))
    for (const auto& group : network_detail::similar_curve_groups(net, opt.max_clusters, opt.seed)) {
      int n = 0;
      for (int c : group) n += chosen[c];
      EXPECT_LE(n, 1) << "eq. (9)";
    }
}

// The table's legs, 5.6 cm across, leave no room for the knots of a 10 mm rope two knot sizes
// apart (they are left out, and no net is made of the rest); a 5 mm rope's knots fit.
SelectOptions with_a_5mm_rope() {
  SelectOptions opt;
  opt.max_crowd_rounds = 30;
  opt.rope_radius = 0.0025;
  opt.knot_size = 6 * opt.rope_radius;
  return opt;
}

TEST(Select, EveryConstraintHoldsOnTheSolution) {
  for (const char* shape : {"dumbbell", "table", "mug", "sphere"}) {
    SCOPED_TRACE(shape);
    SelectOptions opt = std::string(shape) == "table" ? with_a_5mm_rope() : SelectOptions{};
    opt.max_crowd_rounds = 30;  // the crowded-knot rows on, as they are off in the pipeline
    expect_constraints_hold(select_on(std::string("shape:") + shape, opt), opt);
  }
}

TEST(Select, CutsReconnectADisconnectedChoice) {
  // Two meridians of a torus and the shortest net: the first solve takes no curve at all
  // (nothing asks for one), which leaves two separate loops; cuts must join them.
  const TriMesh torus = compute_intake(load_input("shape:torus")).surface;
  const MeshAdjacency adj(torus);
  std::vector<KeyLoop> loops;
  for (double offset : {-0.2, 0.2}) {
    KeyLoop l;
    l.curve = plane_sections(torus, adj, Vec3::UnitX(), offset).front();
    l.length = l.curve.length();
    l.source = LoopSource::kFallback;
    loops.push_back(l);
  }
  // Sides for the loops (the selection reads them only through the curves' contacts).
  SelectOptions opt;
  opt.minimize_length = true;
  // The two made-up loops' sides leave a cap rope on the curves' side of its knot, which the
  // knot rule refuses (knot_rules.h); the cuts are what this test is about.
  opt.knot_gap_margin = -M_PI;
  const Selected s = select_on("shape:torus", opt, &loops);
  EXPECT_GE(s.sel.stats.rounds, 2) << "the cut loop ran";
  EXPECT_EQ(connected_components(s.sel.graph), 1);
  EXPECT_GE(s.sel.stats.selected, 2);
  for (const auto& inc : incident_halfedges(s.sel.graph)) EXPECT_EQ(inc.size(), 4u);
}

TEST(Select, EndingLoopCapsGiveDegreeFour) {
  const Selected s = select_on("shape:dumbbell");
  int ending = 0;
  for (const RopeEdge& e : s.sel.graph.edges) ending += e.kind == EdgeKind::kEnding;
  EXPECT_GT(ending, 0) << "the balls are closed by caps";
  EXPECT_GE(s.sel.stats.ending_loops, 2);
  for (const auto& inc : incident_halfedges(s.sel.graph)) EXPECT_EQ(inc.size(), 4u);
  EXPECT_EQ(s.sel.graph.rotation.size(), s.sel.graph.nodes.size());
}

// Every crossing of two ropes is a knot: the embedding the rotation describes has the
// surface's Euler characteristic. The chords joining curves to their ports once crossed other
// curves unseen (the tori, 3holes). Here on the selected nets of the built-in objects of genus
// 0 and 1; the corpus tier checks it on every written net.
TEST(Select, EveryCrossingOfTwoRopesIsAKnot) {
  for (const std::string input : {std::string("shape:torus"), std::string("shape:sphere")}) {
    const Selected s = select_on(input);
    const RopeGraph& g = s.sel.graph;
    const int surface_chi = s.mesh.num_vertices() - s.mesh.num_faces() / 2;
    EXPECT_EQ(g.num_nodes() - g.num_edges() + rotation_faces(g), surface_chi) << input;
    EXPECT_EQ(s.sel.stats.unknotted_crossings, 0) << input;
  }
}

// Two ropes between the same two knots bounding an empty face fall onto one another when
// shortened and leave both knots pulled one way (spot and the hammer had such faces): the
// network stage merges their knots, and what it hands over has none left.
TEST(Select, NoTwoRopesOfAFaceFallOntoOneAnother) {
  int merged = 0;
  for (const std::string input : {testing::mesh_path("hammer.obj"), testing::mesh_path("spot.obj")}) {
    const Selected s = select_on(input);
    const RopeGraph& g = s.sel.graph;
    const SurfaceDistance distance(s.mesh);
    ShortenOptions shorten;
    shorten.clearance = SelectOptions{}.rope_radius;
    shorten.spacing = mean_edge_length(s.mesh);
    EXPECT_EQ(digons_falling_together(g, distance, shorten, 6 * shorten.clearance), 0) << input;
    const int surface_chi = s.mesh.num_vertices() - s.mesh.num_faces() / 2;
    EXPECT_EQ(g.num_nodes() - g.num_edges() + rotation_faces(g), surface_chi) << input;
    merged += s.sel.stats.contracted_digons;
  }
  EXPECT_GT(merged, 0);  // the two models do have such faces before the merge
}

TEST(Select, SameInputSameGraph) {
  const Selected a = select_on("shape:table", with_a_5mm_rope()), b = select_on("shape:table", with_a_5mm_rope());
  ASSERT_EQ(a.sel.graph.num_nodes(), b.sel.graph.num_nodes());
  ASSERT_EQ(a.sel.graph.num_edges(), b.sel.graph.num_edges());
  for (int n = 0; n < a.sel.graph.num_nodes(); ++n) EXPECT_EQ(a.sel.graph.nodes[n], b.sel.graph.nodes[n]);
  for (int e = 0; e < a.sel.graph.num_edges(); ++e) EXPECT_EQ(a.sel.graph.edges[e].polyline, b.sel.graph.edges[e].polyline);
}

// A net chosen again with curves left out cannot need fewer relaxations than the net before
// it: given what that one needed, the same program is solved at once, to the same net.
TEST(Select, ANetChosenAgainStartsFromTheRelaxationsItNeeded) {
  const Selected first = select_on("shape:table", with_a_5mm_rope());
  ASSERT_GT(first.sel.relaxations_done, 0);
  SelectOptions again = with_a_5mm_rope();
  again.relaxations_done = first.sel.relaxations_done;
  for (size_t l = 0; l < first.sel.active_loops.size(); ++l)
    if (!first.sel.active_loops[l]) again.dropped_loops.push_back(static_cast<int>(l));
  const SelectResult second = select_rope_net(first.mesh, first.loops.loops, first.trace, again);
  EXPECT_LT(second.stats.rounds, first.sel.stats.rounds);
  EXPECT_EQ(second.selected, first.sel.selected);
  EXPECT_EQ(second.active_loops, first.sel.active_loops);
  ASSERT_EQ(second.graph.num_nodes(), first.sel.graph.num_nodes());
  for (int n = 0; n < second.graph.num_nodes(); ++n) EXPECT_EQ(second.graph.nodes[n], first.sel.graph.nodes[n]);
}

// The selection's work budget (simplex iterations × program size): one never reached changes
// nothing; one spent before the program is solved gives no net, with the reason, rather than a
// relaxed program (an unfinished search shows nothing infeasible).
TEST(Select, AWorkBudgetEndsTheSelectionWithItsReason) {
  const Selected free = select_on("shape:table", with_a_5mm_rope());
  EXPECT_GT(free.sel.stats.simplex_work, 0);
  SelectOptions roomy = with_a_5mm_rope();
  roomy.max_simplex_work = 10 * free.sel.stats.simplex_work;
  const SelectResult same = select_rope_net(free.mesh, free.loops.loops, free.trace, roomy);
  EXPECT_EQ(same.selected, free.sel.selected);
  EXPECT_EQ(same.stats.relaxations, free.sel.stats.relaxations);
  SelectOptions tight = with_a_5mm_rope();
  tight.max_simplex_work = 1;
  try {
    select_rope_net(free.mesh, free.loops.loops, free.trace, tight);
    ADD_FAILURE() << "a net was chosen on no work";
  } catch (const NoNetError& e) {
    EXPECT_NE(std::string(e.what()).find("work budget"), std::string::npos) << e.what();
  }
}

// Two key loops that cross at a grazing angle leave a knot where two of its ropes leave in
// one direction, and no assistant curve to leave out there: one loop is left out instead, and
// the net is made of the others.
TEST(Select, TwoKeyLoopsTouchingAtAKnotLeaveOneOut) {
  const TriMesh mesh = compute_intake(load_input("shape:sphere")).surface;
  const MeshAdjacency adj(mesh);
  std::vector<KeyLoop> loops;
  const double tilt = 2e-4;  // radians between the two planes through the centre: their ropes leave the knots within the 1e-3 at which a rotation can be read
  for (const Vec3& n : {Vec3(0, 0, 1), Vec3(0, std::sin(tilt), std::cos(tilt)), Vec3(1, 0, 0), Vec3(0, 1, 0)})
    for (SurfaceCurve& c : plane_sections(mesh, adj, n, 0)) loops.push_back(make_key_loop(mesh, adj, std::move(c), LoopSource::kFallback));
  ASSERT_EQ(loops.size(), 4u);
  const Selected s = select_on("shape:sphere", {}, &loops);
  EXPECT_TRUE(relaxed(s.sel.stats, "in the same direction")) << s.sel.stats.relaxations.size();
  EXPECT_TRUE(!s.sel.active_loops[0] || !s.sel.active_loops[1]);
  for (int n = 0; n < s.sel.graph.num_nodes(); ++n) EXPECT_EQ(s.sel.graph.rotation[n].size(), 4u);
}

TEST(Select, K1K2SetTheDensityAtEndingLoops) {
  // Dumbbell: both neck loops end (the balls), so eq. (7) fixes how many bar curves join them.
  // A 5 mm rope: six knots of a 10 mm one, two knot sizes apart, do not fit round the bar.
  SelectOptions four = with_a_5mm_rope(), six = with_a_5mm_rope();
  four.k1 = four.k2 = 2;
  six.k1 = six.k2 = 3;
  const Selected a = select_on("shape:dumbbell", four), b = select_on("shape:dumbbell", six);
  EXPECT_EQ(a.sel.stats.selected, 2 * four.k1);  // eq. (7): 2k reach each ball's loop, each joins both
  EXPECT_EQ(b.sel.stats.selected, 2 * six.k1);
  EXPECT_LT(a.sel.graph.num_nodes(), b.sel.graph.num_nodes());
}

// A key loop left out from the start (the pipeline does so where two cross at a knot that no
// choice of curves settles) takes no part in the net: no rope runs along it, and the net is
// still one of degree 4. Leaving out every loop leaves nothing to build on.
TEST(Select, AKeyLoopLeftOutTakesNoPartInTheNet) {
  SelectOptions opt;
  opt.excluded_loops = {0};
  const Selected s = select_on("shape:sphere", opt);
  ASSERT_GE(s.loops.loops.size(), 2u);
  EXPECT_EQ(s.sel.active_loops[0], 0);
  const Polyline& left_out = s.loops.loops[0].curve.polyline();
  int key_loop_edges = 0;
  for (const RopeEdge& e : s.sel.graph.edges) {
    if (e.kind != EdgeKind::kKeyLoop) continue;
    ++key_loop_edges;
    const Vec3 middle = point_at_arc_length(e.polyline, 0.5 * polyline_length(e.polyline));
    EXPECT_GT(std::sqrt(squared_distance_to_polyline(middle, left_out)), 0.05);
  }
  EXPECT_GT(key_loop_edges, 0);  // the other loops are in it
  std::vector<int> degree(s.sel.graph.num_nodes(), 0);
  for (const RopeEdge& e : s.sel.graph.edges) ++degree[e.ends[0]], ++degree[e.ends[1]];
  for (int d : degree) EXPECT_EQ(d, 4);

  SelectOptions none;
  for (int l = 0; l < static_cast<int>(s.loops.loops.size()); ++l) none.excluded_loops.push_back(l);
  EXPECT_THROW(select_on("shape:sphere", none), NoNetError);
}

}  // namespace
}  // namespace ropenet
