// Tightness (paper eq. 14) against spherical trigonometry, and penetration depth.
#include <gtest/gtest.h>

#include <cmath>

#include "ropenet/core/frame.h"
#include "ropenet/core/shortest_rope.h"
#include "ropenet/intake/shapes.h"
#include "ropenet/tighten/net_metrics.h"

namespace ropenet {
namespace {

TriMesh unit_sphere() {  // radius 0.5 about the origin
  const TriMesh sphere = make_shape("sphere");
  return to_unit_frame(sphere, frame_of_box(bounding_box(sphere)));
}

// One edge along the great circle in the xz-plane, from the north pole down by `angle`, on the
// sphere of radius `rho`, made the mesh's own shortest rope (so that the reference length and
// the perturbed ones share the tessellation's error).
RopeGraph great_circle_arc(const SurfaceDistance& distance, double rho, double angle) {
  RopeGraph g;
  Polyline arc;
  for (int i = 0; i <= 200; ++i) {
    const double a = angle * i / 200;
    arc.push_back(rho * Vec3(std::sin(a), 0, std::cos(a)));
  }
  ShortenOptions shorten;
  shorten.clearance = rho - 0.5;
  shorten.spacing = 0.005;
  shorten_between_fixed_ends(distance, arc, shorten);
  g.nodes = {arc.front(), arc.back()};
  g.edges.push_back({{0, 1}, arc, EdgeKind::kAssistant});
  return g;
}

TEST(NetMetrics, TightnessOfAGreatCircleArcMatchesSphericalTrigonometry) {
  const TriMesh mesh = unit_sphere();
  const SurfaceDistance distance(mesh);
  TightnessOptions opt;
  opt.step = 0.05;
  opt.clearance = 0.005;
  opt.contact = 0.006;
  opt.spacing = 0.005;
  const double rho = 0.5 + opt.clearance;
  for (const double angle : {M_PI / 4, M_PI / 2}) {
    const Tightness t = net_tightness(distance, great_circle_arc(distance, rho, angle), opt);
    ASSERT_EQ(t.sampled_edges, 1);
    // The midpoint pushed aside by β = step/ρ: each half becomes the hypotenuse of a right
    // spherical triangle with legs angle/2 and β.
    const double beta = opt.step / rho;
    const double half = std::acos(std::cos(angle / 2) * std::cos(beta));
    const double expected = (2 * rho * half - rho * angle) / (2 * rho * std::sin(beta / 2));
    // 15 %: the icosphere has 5120 faces, and the rate is a second-order effect of the step.
    EXPECT_NEAR(t.max, expected, 0.15 * expected) << "arc of " << angle << " rad";
    EXPECT_GT(t.min, 0);  // a geodesic resists being pushed aside either way
  }
}

TEST(NetMetrics, ShorterArcsHoldMoreFirmly) {
  // The rate grows like step / (length / 2): a short rope is harder to push aside.
  const TriMesh mesh = unit_sphere();
  const SurfaceDistance distance(mesh);
  TightnessOptions opt;
  opt.spacing = 0.005;
  const Tightness short_arc = net_tightness(distance, great_circle_arc(distance, 0.505, M_PI / 4), opt);
  const Tightness long_arc = net_tightness(distance, great_circle_arc(distance, 0.505, M_PI), opt);
  EXPECT_GT(short_arc.max, long_arc.max);
}

TEST(NetMetrics, MidpointsOffTheSurfaceAreNotSampled) {
  const TriMesh mesh = unit_sphere();
  const SurfaceDistance distance(mesh);
  RopeGraph g;
  g.nodes = {Vec3(-0.6, 0, 0.6), Vec3(0.6, 0, 0.6)};
  g.edges.push_back({{0, 1}, {g.nodes[0], g.nodes[1]}, EdgeKind::kAssistant});
  EXPECT_EQ(net_tightness(distance, g, TightnessOptions{}).sampled_edges, 0);
}

TEST(NetMetrics, PenetrationIsTheDeepestCentreLinePoint) {
  const TriMesh mesh = unit_sphere();
  const SurfaceDistance distance(mesh);
  RopeGraph chord;
  chord.nodes = {Vec3(-0.6, 0.1, 0), Vec3(0.6, 0.1, 0)};
  chord.edges.push_back({{0, 1}, {chord.nodes[0], chord.nodes[1]}, EdgeKind::kAssistant});
  EXPECT_NEAR(max_penetration(distance, chord), 0.4, 2e-3);  // 0.5 − 0.1 at x = 0
  EXPECT_EQ(max_penetration(distance, great_circle_arc(distance, 0.505, M_PI)), 0.0);
}

}  // namespace
}  // namespace ropenet
