// The intake stage: remeshing to the target, unit frame, physical units and mass, --envelope.
#include <gtest/gtest.h>

#include <cmath>

#include "ropenet/core/errors.h"
#include "ropenet/intake/intake.h"
#include "ropenet/intake/shapes.h"
#include "ropenet/pipeline.h"
#include "support/test_support.h"

namespace ropenet {
namespace {

int genus(const TriMesh& m) {
  const int chi = m.num_vertices() - 3 * m.num_faces() / 2 + m.num_faces();
  return (2 - chi) / 2;
}

TEST(Intake, RemeshHitsTheTargetFaceCount) {
  for (const char* input : {"shape:sphere", "shape:cube", "shape:table"}) {
    for (int target : {5000, 20000}) {
      IntakeOptions opt;
      opt.target_faces = target;
      const IntakeResult r = compute_intake(load_input(input), opt);
      EXPECT_NEAR(r.surface.num_faces(), target, 0.1 * target) << input;
      EXPECT_TRUE(MeshAdjacency(r.surface).closed());
    }
  }
}

TEST(Intake, UnitFrameHasLargestSideOneAndRoundTrips) {
  const IntakeResult r = compute_intake(load_input("shape:table"));
  const Box3 box = bounding_box(r.surface);
  EXPECT_NEAR(box.extent().maxCoeff(), 1.0, 0.01);
  EXPECT_LT(box.center().norm(), 0.01);
  const TriMesh model = make_shape("table");
  for (int v = 0; v < model.num_vertices(); v += 97) {
    const Vec3 p = model.vertex(v);
    EXPECT_TRUE(r.frame.to_model(r.frame.to_unit(p)).isApprox(p, 1e-14));
  }
  EXPECT_NEAR(r.frame.scale, 1.0 / 1.2, 0.01);  // the table top is 1.2 m long
}

TEST(Intake, VolumeAndCentroidMatchAnalyticShapes) {
  struct Case { const char* shape; double volume_m3; };
  const double pi = M_PI;
  // Physical size from --unit-m 1: the shapes are modelled in metres.
  const Case cases[] = {{"sphere", 4.0 / 3 * pi * 0.125},
                        {"cube", 1.0},
                        {"torus", 2 * pi * pi * 0.35 * 0.15 * 0.15},
                        {"capsule", pi * 0.04 * 0.6 + 4.0 / 3 * pi * 0.008}};
  for (const Case& c : cases) {
    IntakeOptions opt;
    opt.unit_m = 1.0;
    const TriMesh shape = make_shape(c.shape);
    const IntakeResult r = compute_intake(load_input(std::string("shape:") + c.shape), opt);
    EXPECT_NEAR(r.volume_m3, c.volume_m3, 0.01 * c.volume_m3) << c.shape;
    const Vec3 cog_model = r.frame.to_model(r.center_of_gravity);
    EXPECT_LT((cog_model - bounding_box(shape).center()).norm(), 1e-3) << c.shape;
    EXPECT_NEAR(r.mass_kg, 2000 * r.volume_m3, 1e-9 * r.mass_kg) << c.shape;  // stone
  }
}

TEST(Intake, HeightUnitsAndMassOptions) {
  const RawMesh capsule = load_input("shape:capsule");  // 1.0 m tall along z
  IntakeOptions opt;
  opt.height_m = 3.0;
  IntakeResult r = compute_intake(capsule, opt);
  EXPECT_NEAR(r.meters_per_unit, 3.0, 1e-9);
  IntakeOptions by_unit;
  by_unit.unit_m = 3.0;
  const IntakeResult r2 = compute_intake(capsule, by_unit);
  EXPECT_NEAR(r2.volume_m3, r.volume_m3, 1e-12);
  EXPECT_NEAR(r2.volume_m3 / compute_intake(capsule).volume_m3, 27.0, 1e-6);
  IntakeOptions massive;
  massive.mass_kg = 123.0;
  EXPECT_DOUBLE_EQ(compute_intake(capsule, massive).mass_kg, 123.0);
  IntakeOptions dense;
  dense.density_kg_m3 = 1000;
  EXPECT_NEAR(compute_intake(capsule, dense).mass_kg, 1000 * compute_intake(capsule).volume_m3, 1e-9);
  IntakeOptions sideways;  // x up: the capsule is 0.4 m wide, so 1 m along x scales it 2.5×
  sideways.up = Vec3::UnitX();
  sideways.height_m = 1.0;
  EXPECT_NEAR(compute_intake(capsule, sideways).meters_per_unit, 2.5, 1e-2);
  // Given no size, a built-in object keeps the metres it is modelled in, whatever its up.
  sideways.height_m.reset();
  EXPECT_DOUBLE_EQ(compute_intake(capsule, sideways).meters_per_unit, 1.0);
}

// Where the mass is assumed (density × volume at the height given, 1 m if none), a plate 50
// times as wide as it is thick along up — a flat mesh, or one read with the wrong up axis — and
// a solid past 10 t are refused as bad input naming what to give; given the mass, or the right
// up, they are taken (issue [3/5], plausible inputs).
TEST(Intake, AnAssumedMassOfAFlatOrTooHeavyObjectIsRefusedUnlessTheMassIsGiven) {
  RawMesh plate = load_input("shape:cube");  // side 1 m
  for (Vec3& p : plate.points) p.z() *= 0.02;
  try {
    compute_intake(plate);
    ADD_FAILURE() << "a flat plate was taken with an assumed mass";
  } catch (const InputError& e) {
    const std::string m = e.what();
    for (const char* option : {"--up", "--height-m", "--mass-kg"}) EXPECT_NE(m.find(option), std::string::npos) << m;
  }
  IntakeOptions weighed;
  weighed.mass_kg = 40;
  const IntakeResult given = compute_intake(plate, weighed);
  EXPECT_FALSE(given.mass_assumed);
  EXPECT_DOUBLE_EQ(given.mass_kg, 40);
  IntakeOptions on_edge;
  on_edge.up = Vec3::UnitX();
  const IntakeResult stood = compute_intake(plate, on_edge);
  EXPECT_TRUE(stood.mass_assumed);
  EXPECT_NEAR(stood.mass_kg, 2000 * 0.02, 1.0);

  const RawMesh cube = load_input("shape:cube");
  IntakeOptions tall;
  tall.height_m = 2.0;  // 8 m3 of stone: 16 t
  EXPECT_THROW(compute_intake(cube, tall), InputError);
  tall.density_kg_m3 = 1000;  // 8 t
  EXPECT_NEAR(compute_intake(cube, tall).mass_kg, 8000, 50);
  tall.density_kg_m3 = 2000;
  tall.mass_kg = 16000;
  EXPECT_DOUBLE_EQ(compute_intake(cube, tall).mass_kg, 16000);
}

TEST(Intake, BadOptionsAreUsageErrors) {
  const RawMesh cube = load_input("shape:cube");
  IntakeOptions opt;
  opt.target_faces = 10;
  EXPECT_THROW(compute_intake(cube, opt), UsageError);
  opt = {};
  opt.height_m = -1;
  EXPECT_THROW(compute_intake(cube, opt), UsageError);
  opt = {};
  opt.height_m = 1;
  opt.unit_m = 1;
  EXPECT_THROW(compute_intake(cube, opt), UsageError);
  opt = {};
  opt.repair.forced_alpha_unit = 2.0;
  EXPECT_THROW(compute_intake(cube, opt), UsageError);
}

TEST(Intake, ParseUp) {
  EXPECT_TRUE(parse_up("z").isApprox(Vec3::UnitZ()));
  EXPECT_TRUE(parse_up("-y").isApprox(-Vec3::UnitY()));
  EXPECT_TRUE(parse_up("+x").isApprox(Vec3::UnitX()));
  EXPECT_TRUE(parse_up("0,0,2").isApprox(Vec3::UnitZ()));
  EXPECT_THROW(parse_up("w"), UsageError);
  EXPECT_THROW(parse_up("0,0,0"), UsageError);
  EXPECT_THROW(parse_up("1,2"), UsageError);
}

TEST(Intake, LargeEnvelopeClosesTheMugHandle) {
  const RawMesh mug = load_input("shape:mug");
  EXPECT_EQ(genus(compute_intake(mug).surface), 1);
  IntakeOptions opt;
  opt.repair.forced_alpha_unit = 0.3;  // a ball this big cannot pass through the handle
  const IntakeResult r = compute_intake(mug, opt);
  EXPECT_EQ(r.repair, "wrapped");
  EXPECT_EQ(genus(r.surface), 0);
}

}  // namespace
}  // namespace ropenet
