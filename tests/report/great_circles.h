// A hand-made valid net for validator tests: two great circles on a sphere, crossing at the
// poles — two knots of degree 4, four half-circle edges, a circuit that turns at every knot.
#pragma once

#include <cmath>

#include "ropenet/core/frame.h"
#include "ropenet/intake/shapes.h"
#include "ropenet/pipeline.h"

namespace ropenet::testing {

// Half circle of radius r from the north pole (0,0,r) to the south pole through direction
// `side` (a unit vector in the xy-plane), in `steps` pieces.
inline Polyline half_circle(double r, const Vec3& side, int steps = 180) {
  Polyline line;
  for (int i = 0; i <= steps; ++i) {
    const double a = M_PI * i / steps;
    line.push_back(r * (std::cos(a) * Vec3::UnitZ() + std::sin(a) * side));
  }
  return line;
}

// A run result holding the sphere shape (unit frame radius 0.5) and the two circles.
inline RunResult great_circle_result() {
  RunResult r;
  r.input_path = "shape:sphere";
  const TriMesh sphere = make_shape("sphere");
  r.intake.frame = frame_of_box(bounding_box(sphere));
  r.intake.surface = to_unit_frame(sphere, r.intake.frame);
  r.intake.meters_per_unit = 1;
  r.intake.mass_kg = 1000;
  for (Stage s : {Stage::kIntake, Stage::kLoops, Stage::kField, Stage::kCurves, Stage::kSelect,
                  Stage::kTighten})
    r.completed.push_back(s);
  RopeGraph g;
  const double radius = 0.5;
  g.nodes = {Vec3(0, 0, radius), Vec3(0, 0, -radius)};  // N = 0, S = 1
  // e0: N→S via +x, e1: S→N via −x, e2: N→S via +y, e3: S→N via −y.
  g.edges.push_back({{0, 1}, half_circle(radius, Vec3::UnitX()), EdgeKind::kKeyLoop});
  g.edges.push_back({{1, 0}, reversed(half_circle(radius, -Vec3::UnitX())), EdgeKind::kKeyLoop});
  g.edges.push_back({{0, 1}, half_circle(radius, Vec3::UnitY()), EdgeKind::kAssistant});
  g.edges.push_back({{1, 0}, reversed(half_circle(radius, -Vec3::UnitY())), EdgeKind::kAssistant});
  // Counter-clockwise seen from outside: at N about +z (+x, +y, −x, −y); at S about −z
  // (+x, −y, −x, +y).
  g.rotation = {{HalfEdgeRef{0, 0}, HalfEdgeRef{2, 0}, HalfEdgeRef{1, 1}, HalfEdgeRef{3, 1}},
                {HalfEdgeRef{0, 1}, HalfEdgeRef{3, 0}, HalfEdgeRef{1, 0}, HalfEdgeRef{2, 1}}};
  g.circuit = {{0, 0, 1, true}, {3, 1, 0, true}, {1, 0, 1, false}, {2, 1, 0, false}};
  r.net = g;
  return r;
}

}  // namespace ropenet::testing
