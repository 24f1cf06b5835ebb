// Reinforcement loops (paper §5.2): closed, simple, field-aligned loops through given points.
#include <gtest/gtest.h>

#include <cmath>

#include "ropenet/hoist/reinforcement_loops.h"
#include "ropenet/pipeline.h"

namespace ropenet {
namespace {

struct CapsuleField {
  RunResult run;  // up to the cross field
};

const CapsuleField& capsule() {
  static const CapsuleField c = [] {
    CapsuleField f;
    RunOptions o;
    o.stop_after = Stage::kField;
    f.run = run_pipeline(load_input("shape:capsule"), "shape:capsule", o);
    return f;
  }();
  return c;
}

// On the capsule (radius 0.2, straight part 0.6) the field follows its key loops: rings round
// the axis and lines along it. Through a point of the straight part, away from the key loops,
// the loop found is closed, simple, passes the point, and follows the field: its c_α per unit
// length is a fraction of a random curve's (about 0.64 α).
TEST(ReinforcementLoops, OnACapsuleTheLoopThroughAPointIsClosedSimpleAndFieldAligned) {
  const CapsuleField& c = capsule();
  const TriMesh& mesh = c.run.intake.surface;
  const Vec3 cog = c.run.intake.center_of_gravity;
  const Vec3 p = cog + Vec3(0.2 * std::cos(M_PI / 4), 0.2 * std::sin(M_PI / 4), -0.15);
  const ReinforcementOptions opt;
  const ReinforcementLoops r = reinforcement_loops(mesh, *c.run.field, c.run.loops->loops, {p}, opt);
  ASSERT_EQ(r.loops.size(), 1u) << (r.notes.empty() ? "" : r.notes.front());
  const KeyLoop& l = r.loops.front();
  const MeshAdjacency adj(mesh);
  EXPECT_EQ(l.source, LoopSource::kReinforcement);
  ASSERT_TRUE(l.curve.closed);
  EXPECT_EQ(l.curve.points.front(), l.curve.points.back());
  EXPECT_EQ(l.curve.num_segments() + 1, static_cast<int>(l.curve.points.size()));
  EXPECT_FALSE(curve_self_intersects(mesh, adj, l.curve));
  EXPECT_GE(l.length, opt.min_length);
  double nearest = INFINITY;
  for (const Vec3& q : l.curve.points) nearest = std::min(nearest, (q - p).norm());
  EXPECT_LT(nearest, 2 * mean_edge_length(mesh));
  EXPECT_LT(loop_alignment_cost(mesh, *c.run.field, l.curve, opt.alpha) / l.length, 0.25 * opt.alpha);
  // It goes round the capsule: a ring (about 2πr) or over both caps (about 2.46).
  EXPECT_GT(l.length, 0.95 * 2 * M_PI * 0.2);
}

// The loop a point gets, once it is a key loop, is not found again (it would add nothing); the
// search gives the same loops every time.
TEST(ReinforcementLoops, ALoopAlongAKeyLoopIsNotAddedAndTheSearchIsDeterministic) {
  const CapsuleField& c = capsule();
  const TriMesh& mesh = c.run.intake.surface;
  const Vec3 p = c.run.intake.center_of_gravity + Vec3(0.2 * std::cos(M_PI / 4), 0.2 * std::sin(M_PI / 4), -0.15);
  const ReinforcementLoops first = reinforcement_loops(mesh, *c.run.field, c.run.loops->loops, {p});
  ASSERT_EQ(first.loops.size(), 1u);
  const ReinforcementLoops again = reinforcement_loops(mesh, *c.run.field, c.run.loops->loops, {p});
  ASSERT_EQ(again.loops.size(), 1u);
  EXPECT_EQ(again.loops[0].curve.points, first.loops[0].curve.points);

  std::vector<KeyLoop> with_it = c.run.loops->loops;
  with_it.push_back(first.loops[0]);
  const ReinforcementLoops next = reinforcement_loops(mesh, *c.run.field, with_it, {p});
  for (const KeyLoop& l : next.loops) {
    double along = 0;  // length within 0.03 of the first loop
    for (int s = 0; s < l.curve.num_segments(); ++s) {
      double d = INFINITY;
      for (const Vec3& q : first.loops[0].curve.points) d = std::min(d, (q - l.curve.points[s]).norm());
      if (d < 0.03) along += (l.curve.points[s + 1] - l.curve.points[s]).norm();
    }
    EXPECT_LT(along, 0.5 * l.length) << "the same loop was found again";
  }
}

// Loops keep off the field's singularities, so one could never close at a singular vertex: a
// point there starts its loop from the nearest vertex a loop may pass.
TEST(ReinforcementLoops, APointAtASingularityStillGetsALoop) {
  const CapsuleField& c = capsule();
  const TriMesh& mesh = c.run.intake.surface;
  int singular = -1;
  for (const Singularity& s : c.run.field->singularities)
    if (s.vertex >= 0) singular = s.vertex;
  ASSERT_GE(singular, 0) << "a capsule (genus 0) has singularities";
  const Vec3 p = mesh.vertex(singular);
  const ReinforcementLoops r = reinforcement_loops(mesh, *c.run.field, c.run.loops->loops, {p});
  ASSERT_EQ(r.loops.size(), 1u) << (r.notes.empty() ? "" : r.notes.front());
  double nearest = INFINITY;
  for (const Vec3& q : r.loops[0].curve.points) nearest = std::min(nearest, (q - p).norm());
  EXPECT_LT(nearest, 3 * mean_edge_length(mesh));
}

// c_α (Campen et al. 2012) grows with misalignment: a loop along the field costs about its
// length, the same loop measured with α = 1 costs exactly its length.
TEST(ReinforcementLoops, AlignmentCostIsTheLengthAtAlphaOne) {
  const CapsuleField& c = capsule();
  const KeyLoop& equator = c.run.loops->loops.front();
  const double at_one = loop_alignment_cost(c.run.intake.surface, *c.run.field, equator.curve, 1);
  EXPECT_NEAR(at_one, equator.curve.length(), 1e-9);
  EXPECT_GE(loop_alignment_cost(c.run.intake.surface, *c.run.field, equator.curve, 30), at_one);
}

}  // namespace
}  // namespace ropenet
