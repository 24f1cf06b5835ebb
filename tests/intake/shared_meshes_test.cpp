// Every broken input in ../shared/meshes/bad/: a correct closed surface or the expected clear
// error, never a crash. The expected outcome of each bad file is stated here, with the reason.
// (The good models' intake is checked on the corpus tier's runs: tests/corpus/.)
#include <gtest/gtest.h>

#include "backends/cgal/cgal_backend.h"
#include "ropenet/core/aabb_tree.h"
#include "ropenet/core/errors.h"
#include "ropenet/intake/intake.h"
#include "ropenet/pipeline.h"
#include "support/test_support.h"

namespace ropenet {
namespace {

struct Expectation {
  const char* file;
  const char* repair;  ///< expected input.repair, or nullptr when an InputError is expected
  const char* error;   ///< substring of the error message (file:line: reason)
};

// Broken or awkward inputs, each with its outcome:
const Expectation kBad[] = {
    // Binary STL of a closed part (3878 triangles, size matches the header): welds closed.
    {"bad/busted.STL", "none", nullptr},
    // OFF cube with comments after the header and on a vertex line: reads as a cube.
    {"bad/comments.off", "none", nullptr},
    // Cube missing its bottom: open, wrapped.
    {"bad/cube_no_bottom.obj", "wrapped", nullptr},
    // Only a comment: nothing to wrap.
    {"bad/empty.obj", nullptr, "empty.obj: no faces"},
    // A vertex colour is "nan"; coordinates are finite and colours are ignored: a cube.
    {"bad/nancolor.obj", "none", nullptr},
    // Quads with negative (relative) indices: a cube.
    {"bad/negative_indices.obj", "none", nullptr},
    // Line 9 has a face with two vertices.
    {"bad/notenoughindices.obj", nullptr, "notenoughindices.obj:9: face with fewer than 3 vertices"},
    // A sheet with holes: open, wrapped into a thin closed slab.
    {"bad/plane_holes.obj", "wrapped", nullptr},
    // One non-planar pentagon: triangulated, open, wrapped.
    {"bad/polygonfaces.obj", "wrapped", nullptr},
    // 100 unconnected triangles: wrapped.
    {"bad/soup.stl", "wrapped", nullptr},
    // A cube and a tetrahedron sharing a corner region: non-manifold after welding, wrapped.
    {"bad/two_objects.obj", "wrapped", nullptr},
    // "OFF8 6 12" glued header and odd whitespace: reads as a cube.
    {"bad/whitespace.off", "none", nullptr},
};

void PrintTo(const Expectation& e, std::ostream* os) { *os << e.file; }

class SharedMesh : public ::testing::TestWithParam<Expectation> {};

void check_intake(const Expectation& e) {
  const std::string path = testing::mesh_path(e.file);
  if (!e.repair) {
    try {
      compute_intake(load_input(path));
      FAIL() << e.file << " should be refused";
    } catch (const InputError& err) {
      EXPECT_NE(std::string(err.what()).find(e.error), std::string::npos) << err.what();
      EXPECT_EQ(std::string(err.what()).find('\n'), std::string::npos);  // one line
    }
    return;
  }
  const RawMesh raw = load_input(path);
  const IntakeResult r = compute_intake(raw);
  EXPECT_EQ(r.repair, e.repair) << e.file;
  const TriMesh& s = r.surface;
  EXPECT_TRUE(MeshAdjacency(s).closed()) << e.file;
  EXPECT_GT(mass_properties(s).volume, 0) << e.file;
  EXPECT_FALSE(cgal::does_self_intersect(s)) << e.file;
  EXPECT_NEAR(s.num_faces(), 20000, 2000) << e.file;
  EXPECT_NEAR(bounding_box(s).extent().maxCoeff(), 1.0, 0.05) << e.file;
  if (r.repair == std::string("wrapped")) {
    // The envelope contains the input: every input point inside the remeshed envelope, or
    // within half the remeshing edge of it (remeshing moves the surface that little).
    const TriangleTree tree(s);
    const CleanSoup soup = clean_soup(raw);
    int outside = 0;
    for (const Vec3& p : soup.points) {
      const Vec3 u = r.frame.to_unit(p);
      if (!tree.inside(u) && tree.distance(u) > 0.5 * r.target_edge_unit) ++outside;
    }
    EXPECT_EQ(outside, 0) << e.file;
  }
}

TEST_P(SharedMesh, IntakeGivesAClosedSurfaceOrAClearError) { check_intake(GetParam()); }

std::string name_of(const ::testing::TestParamInfo<Expectation>& info) {
  std::string n = info.param.file;
  for (char& c : n)
    if (!isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
}

INSTANTIATE_TEST_SUITE_P(Bad, SharedMesh, ::testing::ValuesIn(kBad), name_of);

}  // namespace
}  // namespace ropenet
