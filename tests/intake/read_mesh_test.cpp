// Tests of the mesh readers: the shared test meshes, broken inputs, and small in-memory files.
#include "ropenet/intake/read_mesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "ropenet/core/errors.h"

namespace {

using ropenet::InputError;
using ropenet::MeshFormat;
using ropenet::parse_mesh;
using ropenet::RawMesh;
using ropenet::read_mesh;
using ropenet::Vec3;

std::string mesh_file(const std::string& name) { return std::string(ROPENET_MESH_DIR) + "/" + name; }

/// Every polygon has ≥ 3 corners, all of them valid point indices; all points finite.
void expect_valid(const RawMesh& mesh) {
  for (const Vec3& p : mesh.points) ASSERT_TRUE(p.allFinite());
  for (const auto& poly : mesh.polygons) {
    ASSERT_GE(poly.size(), 3u);
    for (int v : poly) {
      ASSERT_GE(v, 0);
      ASSERT_LT(v, static_cast<int>(mesh.points.size()));
    }
  }
}

/// Runs `f`, expects an InputError whose one-line message contains every one of `parts`.
InputError expect_input_error(const std::function<void()>& f,
                              const std::vector<std::string>& parts) {
  try {
    f();
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_EQ(message.find('\r'), std::string::npos) << message;
    for (const std::string& part : parts)
      EXPECT_NE(message.find(part), std::string::npos) << "'" << part << "' not in: " << message;
    return e;
  }
  ADD_FAILURE() << "no InputError";
  return InputError("", 0, "");
}

InputError expect_parse_error(const std::string& bytes, const std::string& name, MeshFormat format,
                              const std::vector<std::string>& parts) {
  return expect_input_error([&] { parse_mesh(bytes, name, format); }, parts);
}

// --- binary serialisation for the PLY/STL tests ----------------------------------------------

bool host_is_big_endian() {
  const std::uint16_t one = 1;
  unsigned char b[2];
  std::memcpy(b, &one, 2);
  return b[0] == 0;
}

class ByteWriter {
 public:
  explicit ByteWriter(bool big_endian) : big_endian_(big_endian) {}
  template <class T>
  ByteWriter& put(T value) {
    char b[sizeof(T)];
    std::memcpy(b, &value, sizeof(T));
    if (big_endian_ != host_is_big_endian()) std::reverse(b, b + sizeof(T));
    bytes_.append(b, sizeof(T));
    return *this;
  }
  ByteWriter& text(const std::string& s) {
    bytes_ += s;
    return *this;
  }
  const std::string& bytes() const { return bytes_; }

 private:
  bool big_endian_;
  std::string bytes_;
};

const std::vector<Vec3> kTetraPoints = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
const std::vector<std::vector<int>> kTetraFaces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};

void expect_tetrahedron(const RawMesh& mesh) {
  expect_valid(mesh);
  ASSERT_EQ(mesh.points.size(), 4u);
  for (int v = 0; v < 4; ++v) EXPECT_EQ(mesh.points[v], kTetraPoints[v]) << v;
  EXPECT_EQ(mesh.polygons, kTetraFaces);
}

/// A tetrahedron as binary PLY: float x y z, then a uchar/int vertex_indices list.
std::string tetra_ply_binary(bool big_endian) {
  ByteWriter w(big_endian);
  w.text(std::string("ply\nformat ") + (big_endian ? "binary_big_endian" : "binary_little_endian") +
         " 1.0\ncomment tetra\nelement vertex 4\nproperty float x\nproperty float y\n"
         "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n");
  for (const Vec3& p : kTetraPoints)
    w.put(static_cast<float>(p.x())).put(static_cast<float>(p.y())).put(static_cast<float>(p.z()));
  for (const auto& f : kTetraFaces) {
    w.put(static_cast<std::uint8_t>(3));
    for (int v : f) w.put(static_cast<std::int32_t>(v));
  }
  return w.bytes();
}

/// A tetrahedron as binary STL (every triangle with its own corners).
std::string tetra_stl_binary(const std::string& header80) {
  ByteWriter w(false);
  std::string header = header80;
  header.resize(80, ' ');
  w.text(header).put(static_cast<std::uint32_t>(kTetraFaces.size()));
  for (const auto& f : kTetraFaces) {
    for (int k = 0; k < 3; ++k) w.put(0.0f);  // normal
    for (int v : f)
      for (int k = 0; k < 3; ++k) w.put(static_cast<float>(kTetraPoints[v][k]));
    w.put(static_cast<std::uint16_t>(0));
  }
  return w.bytes();
}

const char* const kTetraObj =
    "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
const char* const kTetraOff =
    "OFF\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
const char* const kTetraPlyAscii =
    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
    "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
const char* const kTetraStlAscii =
    "solid tetra\n"
    "facet normal 0 0 -1\n outer loop\n  vertex 0 0 0\n  vertex 0 1 0\n  vertex 1 0 0\n"
    " endloop\nendfacet\n"
    "facet normal 0 -1 0\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n  vertex 0 0 1\n"
    " endloop\nendfacet\n"
    "facet normal -1 0 0\n outer loop\n  vertex 0 0 0\n  vertex 0 0 1\n  vertex 0 1 0\n"
    " endloop\nendfacet\n"
    "facet normal 1 1 1\n outer loop\n  vertex 1 0 0\n  vertex 0 1 0\n  vertex 0 0 1\n"
    " endloop\nendfacet\n"
    "endsolid tetra\n";

// --- shared meshes -----------------------------------------------------------------------------

/// (file, faces) rows of the table in SOURCES.md.
std::vector<std::pair<std::string, std::size_t>> listed_models() {
  std::ifstream in(mesh_file("SOURCES.md"));
  std::vector<std::pair<std::string, std::size_t>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.size() < 2 || line[0] != '|') continue;
    std::stringstream cells(line.substr(1));
    std::string file, faces;
    std::getline(cells, file, '|');
    std::getline(cells, faces, '|');
    auto strip = [](std::string s) {
      s.erase(0, s.find_first_not_of(' '));
      s.erase(s.find_last_not_of(' ') + 1);
      return s;
    };
    file = strip(file);
    faces = strip(faces);
    if (faces.empty() || faces.find_first_not_of("0123456789") != std::string::npos) continue;
    rows.emplace_back(file, std::stoul(faces));
  }
  return rows;
}

TEST(ReadMesh, EveryListedModelHasItsFaceCount) {
  const auto rows = listed_models();
  ASSERT_GE(rows.size(), 15u);
  for (const auto& [file, faces] : rows) {
    SCOPED_TRACE(file);
    const RawMesh mesh = read_mesh(mesh_file(file));
    EXPECT_EQ(mesh.polygons.size(), faces);
    EXPECT_EQ(mesh.format, file.substr(file.rfind('.') + 1));
    EXPECT_GT(mesh.points.size(), 3u);
    expect_valid(mesh);
  }
}

TEST(ReadMesh, CubeObjIgnoresTexturesAndNormals) {
  const RawMesh mesh = read_mesh(mesh_file("cube.obj"));
  EXPECT_EQ(mesh.polygons.size(), 48u);
  EXPECT_EQ(mesh.points[0], Vec3(1, 1, -1));
  EXPECT_EQ(mesh.polygons[0], (std::vector<int>{17, 14, 25}));  // "f 18/1/1 15/2/1 26/3/1"
}

TEST(ReadMesh, BadEmptyObjHasNoFaces) {
  const InputError e = expect_input_error([] { read_mesh(mesh_file("bad/empty.obj")); },
                                          {"empty.obj", "no faces"});
  EXPECT_EQ(e.line(), 0);
  EXPECT_EQ(e.reason(), "no faces");
}

TEST(ReadMesh, BadNotEnoughIndicesNamesLine9) {
  const InputError e =
      expect_input_error([] { read_mesh(mesh_file("bad/notenoughindices.obj")); },
                         {"notenoughindices.obj:9:", "face with fewer than 3 vertices"});
  EXPECT_EQ(e.line(), 9);
}

TEST(ReadMesh, BadNanColorReadsFine) {
  const RawMesh mesh = read_mesh(mesh_file("bad/nancolor.obj"));
  expect_valid(mesh);
  EXPECT_EQ(mesh.points.size(), 8u);
  EXPECT_EQ(mesh.polygons.size(), 12u);
  EXPECT_EQ(mesh.points[6], Vec3(0.5, 0.5, -0.5));  // the vertex whose colour is nan
  EXPECT_EQ(mesh.polygons[0], (std::vector<int>{1, 3, 0}));
}

TEST(ReadMesh, BadNegativeIndicesResolve) {
  const RawMesh mesh = read_mesh(mesh_file("bad/negative_indices.obj"));
  expect_valid(mesh);
  EXPECT_EQ(mesh.points.size(), 8u);
  ASSERT_EQ(mesh.polygons.size(), 6u);
  for (const auto& poly : mesh.polygons) EXPECT_EQ(poly.size(), 4u);
  EXPECT_EQ(mesh.polygons[0], (std::vector<int>{0, 4, 6, 2}));  // f -8 -4 -2 -6 with 8 vertices
  EXPECT_EQ(mesh.polygons[5], (std::vector<int>{5, 4, 0, 1}));  // f -3 -4 -8 -7
}

TEST(ReadMesh, BadPolygonFacesGivesOnePentagon) {
  const RawMesh mesh = read_mesh(mesh_file("bad/polygonfaces.obj"));
  EXPECT_EQ(mesh.points.size(), 5u);
  ASSERT_EQ(mesh.polygons.size(), 1u);
  EXPECT_EQ(mesh.polygons[0], (std::vector<int>{0, 1, 2, 3, 4}));
}

TEST(ReadMesh, BadTwoObjectsKeepsBoth) {
  const RawMesh mesh = read_mesh(mesh_file("bad/two_objects.obj"));
  expect_valid(mesh);
  EXPECT_EQ(mesh.points.size(), 12u);
  ASSERT_EQ(mesh.polygons.size(), 16u);
  EXPECT_EQ(mesh.polygons.back(), (std::vector<int>{9, 10, 11}));
}

TEST(ReadMesh, BadOffCommentsAndWhitespace) {
  for (const char* file : {"bad/comments.off", "bad/whitespace.off"}) {
    SCOPED_TRACE(file);
    const RawMesh mesh = read_mesh(mesh_file(file));
    expect_valid(mesh);
    EXPECT_EQ(mesh.format, "off");
    ASSERT_EQ(mesh.points.size(), 8u);
    ASSERT_EQ(mesh.polygons.size(), 6u);
    for (const auto& poly : mesh.polygons) EXPECT_EQ(poly.size(), 4u);
    EXPECT_EQ(mesh.points[0], Vec3(1.632993, 0, 1.154701));
    EXPECT_EQ(mesh.points[1], Vec3(0, 1.632993, 1.154701));
    EXPECT_EQ(mesh.points[7], Vec3(0, -1.632993, -1.154701));
    EXPECT_EQ(mesh.polygons[0], (std::vector<int>{0, 1, 2, 3}));
    EXPECT_EQ(mesh.polygons[5], (std::vector<int>{6, 5, 4, 7}));
  }
}

TEST(ReadMesh, BadBustedStlIsAClosedBinaryStl) {
  // Its header says "FileType: Binary" and its size matches 84 + 50·3878: a valid binary STL.
  const RawMesh mesh = read_mesh(mesh_file("bad/busted.STL"));
  expect_valid(mesh);
  EXPECT_EQ(mesh.format, "stl");
  EXPECT_EQ(mesh.polygons.size(), 3878u);
  EXPECT_EQ(mesh.points.size(), 1941u);  // welded
  std::map<std::pair<int, int>, int> edges;
  for (const auto& f : mesh.polygons)
    for (int k = 0; k < 3; ++k) {
      const int a = f[k], b = f[(k + 1) % 3];
      ++edges[{std::min(a, b), std::max(a, b)}];
    }
  for (const auto& [edge, count] : edges) ASSERT_EQ(count, 2);  // closed after welding
}

TEST(ReadMesh, BadSoupStlKeepsSeparateTriangles) {
  const RawMesh mesh = read_mesh(mesh_file("bad/soup.stl"));
  expect_valid(mesh);
  EXPECT_EQ(mesh.polygons.size(), 100u);
  EXPECT_EQ(mesh.points.size(), 300u);  // no two corners coincide
}

TEST(ReadMesh, BadOpenMeshesReadFine) {
  EXPECT_EQ(read_mesh(mesh_file("bad/plane_holes.obj")).polygons.size(), 16747u);
  EXPECT_EQ(read_mesh(mesh_file("bad/cube_no_bottom.obj")).polygons.size(), 40u);
}

// --- files and formats -------------------------------------------------------------------------

TEST(ReadMesh, MissingFile) {
  const std::string path = mesh_file("no_such_mesh.obj");
  const InputError e = expect_input_error([&] { read_mesh(path); }, {path, "cannot open file"});
  EXPECT_EQ(e.file(), path);
  EXPECT_EQ(e.line(), 0);
}

TEST(ReadMesh, DirectoryIsRefused) {
  expect_input_error([] { read_mesh(ROPENET_MESH_DIR); }, {"directory"});
  expect_input_error([] { read_mesh(mesh_file("bad")); }, {"directory"});
}

TEST(ReadMesh, UnknownFormat) {
  expect_parse_error("hello world\n", "notes.txt", MeshFormat::kUnknown,
                     {"notes.txt: ", "unknown format (expected .obj, .off, .ply or .stl)"});
  expect_input_error([] { read_mesh(mesh_file("SOURCES.md")); }, {"SOURCES.md", "unknown format"});
}

TEST(ReadMesh, EmptyFile) {
  expect_parse_error("", "a.obj", MeshFormat::kObj, {"a.obj: empty file"});
  expect_parse_error(" \r\n\t\n", "a.ply", MeshFormat::kPly, {"empty file"});
  expect_parse_error("\n\n", "a", MeshFormat::kUnknown, {"empty file"});
}

TEST(ReadMesh, FormatFromExtension) {
  using ropenet::format_from_extension;
  EXPECT_EQ(format_from_extension("a/b/Model.OBJ"), MeshFormat::kObj);
  EXPECT_EQ(format_from_extension("x.off"), MeshFormat::kOff);
  EXPECT_EQ(format_from_extension("x.Ply"), MeshFormat::kPly);
  EXPECT_EQ(format_from_extension("busted.STL"), MeshFormat::kStl);
  EXPECT_EQ(format_from_extension("x.obj.txt"), MeshFormat::kUnknown);
  EXPECT_EQ(format_from_extension("dir.obj/file"), MeshFormat::kUnknown);
  EXPECT_EQ(format_from_extension("obj"), MeshFormat::kUnknown);
}

TEST(ReadMesh, FormatFromContent) {
  using ropenet::format_from_content;
  EXPECT_EQ(format_from_content(kTetraObj), MeshFormat::kObj);
  EXPECT_EQ(format_from_content("# comment\n\nv 1 2 3\n"), MeshFormat::kObj);
  EXPECT_EQ(format_from_content(kTetraOff), MeshFormat::kOff);
  EXPECT_EQ(format_from_content("  OFF8 6 12\n"), MeshFormat::kOff);
  EXPECT_EQ(format_from_content("STCNOFF\n"), MeshFormat::kOff);
  EXPECT_EQ(format_from_content("OFFICE\n"), MeshFormat::kUnknown);
  EXPECT_EQ(format_from_content(kTetraPlyAscii), MeshFormat::kPly);
  EXPECT_EQ(format_from_content(tetra_ply_binary(false)), MeshFormat::kPly);
  EXPECT_EQ(format_from_content(kTetraStlAscii), MeshFormat::kStl);
  EXPECT_EQ(format_from_content(tetra_stl_binary("solid but binary")), MeshFormat::kStl);
  EXPECT_EQ(format_from_content("just text"), MeshFormat::kUnknown);
}

TEST(ReadMesh, ContentDecidesWhenExtensionIsUnknown) {
  const RawMesh mesh = parse_mesh(kTetraOff, "mesh.dat");
  EXPECT_EQ(mesh.format, "off");
  expect_tetrahedron(mesh);
  EXPECT_EQ(parse_mesh(kTetraPlyAscii, "mesh").format, "ply");
  EXPECT_EQ(parse_mesh(kTetraStlAscii, "mesh").format, "stl");
  EXPECT_EQ(parse_mesh(kTetraObj, "mesh").format, "obj");
}

TEST(ReadMesh, ExtensionDecidesWhenKnown) {
  // OFF text parsed as OBJ: no OBJ statement in it.
  expect_parse_error(kTetraOff, "mesh.obj", MeshFormat::kObj, {"no faces"});
}

// --- OBJ ---------------------------------------------------------------------------------------

TEST(ReadMesh, ObjTetrahedron) {
  const RawMesh mesh = parse_mesh(kTetraObj, "t.obj", MeshFormat::kObj);
  EXPECT_EQ(mesh.format, "obj");
  expect_tetrahedron(mesh);
}

TEST(ReadMesh, ObjNegativeIndices) {
  const RawMesh mesh = parse_mesh(
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -1 -2\nv 0 0 1\nf -4 -3 -1\nf 1 -2 4\n", "n.obj",
      MeshFormat::kObj);
  expect_valid(mesh);
  ASSERT_EQ(mesh.polygons.size(), 3u);
  EXPECT_EQ(mesh.polygons[0], (std::vector<int>{0, 2, 1}));
  EXPECT_EQ(mesh.polygons[1], (std::vector<int>{0, 1, 3}));  // relative to the 4 vertices so far
  EXPECT_EQ(mesh.polygons[2], (std::vector<int>{0, 2, 3}));
}

TEST(ReadMesh, ObjSlashForms) {
  const RawMesh mesh = parse_mesh(
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvt 0 0\nvn 0 0 1\n"
      "f 1/1 3/1 2/1\nf 1/1/1 2/1/1 4/1/1\nf 1//1 4//1 3//1\nf 2 3/1 4//1\n",
      "s.obj", MeshFormat::kObj);
  expect_tetrahedron(mesh);
}

TEST(ReadMesh, ObjPolygonsAndStatementsIgnored) {
  const RawMesh mesh = parse_mesh(
      "# header\nmtllib a.mtl\no thing\ng group\ns 1\nusemtl red\n\n"
      "v 0 0 0 1.0\nv 1 0 0 0.5 0.5 0.5\nv 1 1 0 nan nan nan\nv 0 1 0\nvp 0.5\n"
      "l 1 2\np 3\nf 1 2 3 4 # a quad\n",
      "p.obj", MeshFormat::kObj);
  expect_valid(mesh);
  ASSERT_EQ(mesh.points.size(), 4u);
  EXPECT_EQ(mesh.points[2], Vec3(1, 1, 0));
  ASSERT_EQ(mesh.polygons.size(), 1u);
  EXPECT_EQ(mesh.polygons[0], (std::vector<int>{0, 1, 2, 3}));
}

TEST(ReadMesh, ObjCrlfAndContinuation) {
  const RawMesh mesh = parse_mesh("v 0 0 0\r\nv 1 0 \\\r\n 0\r\nv 0 1 0\r\nf 1 \\\n 2 \\\n 3\r\n",
                                  "c.obj", MeshFormat::kObj);
  ASSERT_EQ(mesh.points.size(), 3u);
  EXPECT_EQ(mesh.points[1], Vec3(1, 0, 0));
  ASSERT_EQ(mesh.polygons.size(), 1u);
  EXPECT_EQ(mesh.polygons[0], (std::vector<int>{0, 1, 2}));
}

TEST(ReadMesh, ByteOrderMarkIsSkipped) {
  const std::string bom = "\xEF\xBB\xBF";
  expect_tetrahedron(parse_mesh(bom + kTetraObj, "b.obj", MeshFormat::kObj));
  expect_tetrahedron(parse_mesh(bom + kTetraOff, "b.off"));
  expect_tetrahedron(parse_mesh(bom + kTetraPlyAscii, "b.ply", MeshFormat::kPly));
  EXPECT_EQ(parse_mesh(bom + kTetraStlAscii, "b").points.size(), 4u);
}

TEST(ReadMesh, ObjIndexZero) {
  const InputError e = expect_parse_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "z.obj",
                                          MeshFormat::kObj, {"z.obj:4:", "index 0"});
  EXPECT_EQ(e.line(), 4);
}

TEST(ReadMesh, ObjIndexOutOfRange) {
  const InputError e = expect_parse_error("v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2 9\n", "r.obj",
                                          MeshFormat::kObj,
                                          {"r.obj:5:", "vertex index 9 out of range", "3 vertices"});
  EXPECT_EQ(e.line(), 5);
  expect_parse_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n", "r.obj", MeshFormat::kObj,
                     {"r.obj:4:", "-4 out of range"});
  expect_parse_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999999999999\n", "r.obj",
                     MeshFormat::kObj, {"r.obj:4:", "out of range"});
}

TEST(ReadMesh, ObjForwardReferenceIsAccepted) {
  const RawMesh mesh =
      parse_mesh("f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n", "fwd.obj", MeshFormat::kObj);
  EXPECT_EQ(mesh.polygons[0], (std::vector<int>{0, 1, 2}));
}

TEST(ReadMesh, ObjVertexErrors) {
  expect_parse_error("v 0 0 0\nv 1 nan 0\n", "a.obj", MeshFormat::kObj,
                     {"a.obj:2:", "non-finite coordinate"});
  expect_parse_error("v 0 0 inf\n", "a.obj", MeshFormat::kObj, {"a.obj:1:", "non-finite"});
  expect_parse_error("v 0 0 1e999\n", "a.obj", MeshFormat::kObj, {"a.obj:1:", "non-finite"});
  expect_parse_error("v 0 0\n", "a.obj", MeshFormat::kObj, {"a.obj:1:", "fewer than 3"});
  expect_parse_error("\nv 0 0x 0\n", "a.obj", MeshFormat::kObj,
                     {"a.obj:2:", "malformed number '0x'"});
  expect_parse_error("v 0 0 0\nf 1 a 1\n", "a.obj", MeshFormat::kObj, {"a.obj:2:", "malformed"});
  expect_parse_error("v 0 0 0\nv 1 0 0\nf 1 2\n", "a.obj", MeshFormat::kObj,
                     {"a.obj:3:", "face with fewer than 3 vertices"});
  expect_parse_error("v 0 0 0\nv 1 0 0\nv 1 1 0\n", "a.obj", MeshFormat::kObj, {"no faces"});
  // Tiny numbers underflow to (almost) zero instead of failing.
  const RawMesh mesh =
      parse_mesh("v 1e-400 +2 -3.5e1\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "a.obj", MeshFormat::kObj);
  EXPECT_EQ(mesh.points[0], Vec3(0, 2, -35));
}

// --- OFF ---------------------------------------------------------------------------------------

TEST(ReadMesh, OffTetrahedron) {
  const RawMesh mesh = parse_mesh(kTetraOff, "t.off", MeshFormat::kOff);
  EXPECT_EQ(mesh.format, "off");
  expect_tetrahedron(mesh);
}

TEST(ReadMesh, OffGluedHeader) {
  const RawMesh mesh = parse_mesh(
      "OFF4 4 6 # counts glued to the keyword\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
      "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n",
      "g.off", MeshFormat::kOff);
  expect_tetrahedron(mesh);
  expect_tetrahedron(parse_mesh("OFF 4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n"
                                "3 0 3 2\n3 1 2 3\n",
                                "g.off", MeshFormat::kOff));
}

TEST(ReadMesh, OffVariantsIgnoreExtraValues) {
  // Colours, normals and texture coordinates after x y z; face colours after the indices.
  const std::string body =
      "\n# comment\n4 4 6\n0 0 0 1 1 1 1\n1 0 0 1 1 1 1\n0 1 0 1 1 1 1\n0 0 1 1 1 1 1\n"
      "3 0 2 1 255 0 0\n3 0 1 3 0.5 0.5 0.5 1\n3 0 3 2\n  3   1 2 3 # last\n";
  for (const char* keyword : {"OFF", "COFF", "NOFF", "CNOFF", "STOFF", "STCOFF", "STCNOFF"}) {
    SCOPED_TRACE(keyword);
    expect_tetrahedron(parse_mesh(keyword + body, "v.off", MeshFormat::kOff));
  }
}

TEST(ReadMesh, OffRefusesUnsupportedVariants) {
  expect_parse_error("OFF BINARY\n4 4 6\n", "b.off", MeshFormat::kOff,
                     {"b.off:1:", "binary OFF is not supported"});
  expect_parse_error("4OFF\n1 1 0\n0 0 0 0\n", "d.off", MeshFormat::kOff, {"d.off:1:", "4D"});
  expect_parse_error("nOFF\n3\n", "n.off", MeshFormat::kOff, {"n.off:1:", "not supported"});
  expect_parse_error("PLY\n", "x.off", MeshFormat::kOff, {"x.off:1:", "expected an OFF header"});
}

TEST(ReadMesh, OffTruncated) {
  const InputError e =
      expect_parse_error("OFF\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n", "t.off",
                         MeshFormat::kOff, {"t.off: ", "truncated: expected 4 faces, found 2"});
  EXPECT_EQ(e.line(), 0);
  expect_parse_error("OFF\n4 4 6\n0 0 0\n1 0 0\n", "t.off", MeshFormat::kOff,
                     {"truncated: expected 4 vertices, found 2"});
  // Huge counts in a tiny file fail fast instead of allocating.
  expect_parse_error("OFF\n4000000000 4000000000 0\n0 0 0\n", "h.off", MeshFormat::kOff,
                     {"truncated: expected 4000000000 vertices, found 1"});
  expect_parse_error("OFF\n3 4000000000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "h.off",
                     MeshFormat::kOff, {"truncated: expected 4000000000000 faces, found 1"});
  expect_parse_error("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4000000000 0 1 2\n", "h.off",
                     MeshFormat::kOff, {"h.off:6:", "3 of its 4000000000"});
}

TEST(ReadMesh, OffFaceErrors) {
  const std::string head = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n";
  expect_parse_error(head + "3 0 1 3\n", "f.off", MeshFormat::kOff,
                     {"f.off:6:", "vertex index 3 out of range (3 vertices)"});
  expect_parse_error(head + "3 0 1 -1\n", "f.off", MeshFormat::kOff, {"f.off:6:", "out of range"});
  expect_parse_error(head + "2 0 1\n", "f.off", MeshFormat::kOff,
                     {"f.off:6:", "face with fewer than 3 vertices"});
  expect_parse_error("OFF\n3 1 0\n0 0 0\n1 x 0\n0 1 0\n3 0 1 2\n", "f.off", MeshFormat::kOff,
                     {"f.off:4:", "malformed number 'x'"});
  expect_parse_error("OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n", "f.off", MeshFormat::kOff,
                     {"f.off:4:", "non-finite"});
  expect_parse_error("# only comments\n#\n", "f.off", MeshFormat::kOff, {"f.off: no faces"});
  expect_parse_error("OFF\n# no counts\n", "f.off", MeshFormat::kOff,
                     {"f.off:2:", "missing vertex and face counts"});
  expect_parse_error("OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", "f.off", MeshFormat::kOff,
                     {"no faces"});
}

// --- PLY ---------------------------------------------------------------------------------------

TEST(ReadMesh, PlyAscii) {
  const RawMesh mesh = parse_mesh(kTetraPlyAscii, "t.ply", MeshFormat::kPly);
  EXPECT_EQ(mesh.format, "ply");
  expect_tetrahedron(mesh);
  // CRLF line endings and the vertex_index spelling.
  std::string crlf = kTetraPlyAscii;
  for (std::size_t i = 0; (i = crlf.find('\n', i)) != std::string::npos; i += 2) crlf.insert(i, "\r");
  const std::string renamed = "vertex_index";
  crlf.replace(crlf.find("vertex_indices"), 14, renamed);
  expect_tetrahedron(parse_mesh(crlf, "t.ply", MeshFormat::kPly));
}

TEST(ReadMesh, PlyBinaryRoundTrip) {
  for (bool big : {false, true}) {
    SCOPED_TRACE(big ? "big endian" : "little endian");
    expect_tetrahedron(parse_mesh(tetra_ply_binary(big), "t.ply", MeshFormat::kPly));
  }
}

TEST(ReadMesh, PlyExtraElementsAndProperties) {
  // An unknown element before the vertices (with a list), coordinates of mixed types among other
  // properties, a face element with a texture-coordinate list before the indices, and an edge
  // element at the end.
  for (bool big : {false, true}) {
    SCOPED_TRACE(big ? "big endian" : "little endian");
    ByteWriter w(big);
    w.text(std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
           " 1.0\nobj_info made by hand\n"
           "element material 2\nproperty uchar red\nproperty list int short weights\n"
           "element vertex 4\nproperty int16 id\nproperty double x\nproperty float32 nx\n"
           "property int y\nproperty uint8 flags\nproperty short z\nproperty float64 quality\n"
           "element face 4\nproperty list uint8 float texcoord\n"
           "property list ushort uint vertex_indices\nproperty char tag\n"
           "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n");
    w.put<std::uint8_t>(1).put<std::int32_t>(2).put<std::int16_t>(-7).put<std::int16_t>(9);
    w.put<std::uint8_t>(2).put<std::int32_t>(0);
    for (int v = 0; v < 4; ++v) {
      const Vec3& p = kTetraPoints[v];
      w.put<std::int16_t>(static_cast<std::int16_t>(v)).put<double>(p.x()).put<float>(0.5f);
      w.put<std::int32_t>(static_cast<std::int32_t>(p.y())).put<std::uint8_t>(255);
      w.put<std::int16_t>(static_cast<std::int16_t>(p.z())).put<double>(0.25);
    }
    for (const auto& f : kTetraFaces) {
      w.put<std::uint8_t>(2).put<float>(0.1f).put<float>(0.2f);
      w.put<std::uint16_t>(3);
      for (int v : f) w.put<std::uint32_t>(static_cast<std::uint32_t>(v));
      w.put<std::int8_t>(-1);
    }
    w.put<std::int32_t>(0).put<std::int32_t>(1);
    expect_tetrahedron(parse_mesh(w.bytes(), "x.ply", MeshFormat::kPly));
  }
  // The same in ASCII, face element first.
  const RawMesh mesh = parse_mesh(
      "ply\nformat ascii 1.0\ncomment faces first\nelement face 1\n"
      "property list uchar int vertex_indices\nproperty uchar red\n"
      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "property float nx\nelement thing 0\nproperty list int int stuff\nend_header\n"
      "3 0 1 2 255\n0 0 0 1\n1 0 0 nan\n0 1 0 1\n",
      "a.ply", MeshFormat::kPly);
  ASSERT_EQ(mesh.points.size(), 3u);
  EXPECT_EQ(mesh.points[1], Vec3(1, 0, 0));
  EXPECT_EQ(mesh.polygons, (std::vector<std::vector<int>>{{0, 1, 2}}));
}

TEST(ReadMesh, PlyTruncatedBinary) {
  const std::string full = tetra_ply_binary(false);
  // Cut inside the third face (each face is 1 + 3·4 bytes).
  const InputError e = expect_parse_error(full.substr(0, full.size() - 13 - 5), "cut.ply",
                                          MeshFormat::kPly,
                                          {"cut.ply: ", "truncated", "element 'face'"});
  EXPECT_EQ(e.line(), 0);
  // Cut inside the vertices.
  const std::size_t data = full.find("end_header\n") + 11;
  expect_parse_error(full.substr(0, data + 12 * 2 + 4), "cut.ply", MeshFormat::kPly,
                     {"truncated", "element 'vertex'"});
  // A quad then a cut triangle: enough bytes for two triangles, so the data runs out while
  // reading, and the message names the item reached.
  ByteWriter w(false);
  w.text("ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\n"
         "property float y\nproperty float z\nelement face 2\nproperty list uchar int "
         "vertex_indices\nend_header\n");
  for (int k = 0; k < 12; ++k) w.put(0.0f);
  w.put<std::uint8_t>(4).put<std::int32_t>(0).put<std::int32_t>(1).put<std::int32_t>(2);
  w.put<std::int32_t>(3).put<std::uint8_t>(3).put<std::int32_t>(0).put<std::int32_t>(1);
  expect_parse_error(w.bytes(), "cut.ply", MeshFormat::kPly,
                     {"truncated", "element 'face' item 1 of 2", "byte offset"});
}

TEST(ReadMesh, PlyHugeCountInSmallFileFailsFast) {
  const std::string bytes =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\nproperty list uchar int "
      "vertex_indices\nend_header\n0123456789";
  expect_parse_error(bytes, "huge.ply", MeshFormat::kPly,
                     {"huge.ply: ", "truncated", "element 'vertex' has 4000000000 items"});
  const std::string faces =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 4000000000\nproperty list uchar int "
      "vertex_indices\nend_header\n" +
      std::string(36, '\0') + "0123456789";
  expect_parse_error(faces, "huge.ply", MeshFormat::kPly,
                     {"truncated", "element 'face' has 4000000000 items", "at most 0"});
  expect_parse_error(
      "ply\nformat ascii 1.0\nelement face 4000000000\nproperty list uchar int vertex_indices\n"
      "end_header\n3 0 1 2\n",
      "huge.ply", MeshFormat::kPly, {"truncated", "element 'face'"});
  // A list length of 4e9 in a small file.
  ByteWriter w(false);
  w.text("ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
         "property float y\nproperty float z\nelement face 1\nproperty list uint int "
         "vertex_indices\nend_header\n");
  for (int k = 0; k < 9; ++k) w.put(0.0f);
  w.put<std::uint32_t>(4000000000u).put<std::int32_t>(0);
  expect_parse_error(w.bytes(), "huge.ply", MeshFormat::kPly, {"truncated", "element 'face'"});
  // An element without properties reads nothing, whatever its count.
  std::string empty_elements = kTetraPlyAscii;
  empty_elements.insert(empty_elements.find("element vertex"), "element nothing 18446744073\n");
  expect_tetrahedron(parse_mesh(empty_elements, "e.ply", MeshFormat::kPly));
}

TEST(ReadMesh, PlyHeaderErrors) {
  expect_parse_error("ply\nformat ascii 1.0\nelement vertex 0\n", "h.ply", MeshFormat::kPly,
                     {"h.ply:3:", "missing end_header"});
  expect_parse_error("ply\nformat binary_middle_endian 1.0\nend_header\n", "h.ply",
                     MeshFormat::kPly, {"h.ply:2:", "bad format line"});
  expect_parse_error("ply\nformat ascii 2.0\nend_header\n", "h.ply", MeshFormat::kPly,
                     {"h.ply:2:", "version"});
  expect_parse_error("ply\nformat ascii\nend_header\n", "h.ply", MeshFormat::kPly,
                     {"h.ply:2:", "bad format line"});
  expect_parse_error("ply\nelement vertex 1\nend_header\n", "h.ply", MeshFormat::kPly,
                     {"h.ply:3:", "format"});
  expect_parse_error("ply\nformat ascii 1.0\nproperty float x\nend_header\n", "h.ply",
                     MeshFormat::kPly, {"h.ply:3:", "property before any element"});
  expect_parse_error("ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\n", "h.ply",
                     MeshFormat::kPly, {"h.ply:4:", "unknown property type 'float128'"});
  expect_parse_error("ply\nformat ascii 1.0\nelement vertex -1\n", "h.ply", MeshFormat::kPly,
                     {"h.ply:3:", "bad element count"});
  expect_parse_error("ply\nformat ascii 1.0\nbanana\nend_header\n", "h.ply", MeshFormat::kPly,
                     {"h.ply:3:", "unexpected"});
  expect_parse_error("plx\n", "h.ply", MeshFormat::kPly, {"h.ply:1:", "not a PLY file"});
  expect_parse_error(
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n"
      "0 0\n",
      "h.ply", MeshFormat::kPly, {"h.ply:3:", "x, y or z"});
  expect_parse_error(
      "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int corners\nend_header\n3 0 1 2\n",
      "h.ply", MeshFormat::kPly, {"h.ply:7:", "vertex_indices"});
}

TEST(ReadMesh, PlyDataErrors) {
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  expect_parse_error(head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", "d.ply", MeshFormat::kPly,
                     {"d.ply:13:", "vertex index 3 out of range (3 vertices)"});
  expect_parse_error(head + "0 0 0\n1 0 0\n0 1 0\n2 0 1\n", "d.ply", MeshFormat::kPly,
                     {"d.ply:13:", "face with fewer than 3 vertices"});
  expect_parse_error(head + "0 0 0\n1 inf 0\n0 1 0\n3 0 1 2\n", "d.ply", MeshFormat::kPly,
                     {"d.ply:11:", "non-finite coordinate"});
  expect_parse_error(head + "0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n", "d.ply", MeshFormat::kPly,
                     {"d.ply:11:", "malformed number 'zero'"});
  expect_parse_error(head + "0 0 0\n1 0 0\n0 1 0\n3 0 1\n", "d.ply", MeshFormat::kPly,
                     {"d.ply:13:", "truncated", "element 'face' item 0 of 1"});
  expect_parse_error(head + "0 0 0\n1 0 0\n0 1 0\n-3 0 1 2\n", "d.ply", MeshFormat::kPly,
                     {"d.ply:13:", "bad list length -3"});
  // Binary NaN coordinate: element and item named.
  ByteWriter w(false);
  w.text("ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
         "property float y\nproperty float z\nelement face 1\nproperty list uchar int "
         "vertex_indices\nend_header\n");
  for (int k = 0; k < 9; ++k) w.put(k == 4 ? std::nanf("") : 0.0f);
  w.put<std::uint8_t>(3).put<std::int32_t>(0).put<std::int32_t>(1).put<std::int32_t>(2);
  const InputError e = expect_parse_error(w.bytes(), "n.ply", MeshFormat::kPly,
                                          {"non-finite coordinate", "element 'vertex' item 1"});
  EXPECT_EQ(e.line(), 0);
  // Only vertices.
  expect_parse_error(
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n0 0 0\n",
      "v.ply", MeshFormat::kPly, {"no faces"});
}

// --- STL ---------------------------------------------------------------------------------------

TEST(ReadMesh, StlAsciiWeldsToFourPoints) {
  const RawMesh mesh = parse_mesh(kTetraStlAscii, "t.stl", MeshFormat::kStl);
  EXPECT_EQ(mesh.format, "stl");
  expect_valid(mesh);
  ASSERT_EQ(mesh.points.size(), 4u);
  ASSERT_EQ(mesh.polygons.size(), 4u);
  // First-seen order: (0,0,0), (0,1,0), (1,0,0), (0,0,1).
  EXPECT_EQ(mesh.points[1], Vec3(0, 1, 0));
  EXPECT_EQ(mesh.points[3], Vec3(0, 0, 1));
  EXPECT_EQ(mesh.polygons[0], (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(mesh.polygons[3], (std::vector<int>{2, 1, 3}));
}

TEST(ReadMesh, StlAsciiToleratesOddLayout) {
  // No normals, upper case, tabs, CRLF, negative zero, no endsolid.
  const RawMesh mesh = parse_mesh(
      "  SOLID\r\n\tFACET\r\n OUTER LOOP\r\n\t\tVERTEX  0 0 0\r\nvertex\t1 0 0\r\n"
      "vertex 0 1 0\r\nendloop\r\nendfacet\r\nfacet normal\r\nouter loop\r\n"
      "vertex -0 0 0\r\nvertex 0 1 0\r\nvertex 0 0 1e0\r\nendloop\r\nendfacet\r\n",
      "o.stl", MeshFormat::kStl);
  expect_valid(mesh);
  EXPECT_EQ(mesh.points.size(), 4u);
  EXPECT_EQ(mesh.polygons.size(), 2u);
}

TEST(ReadMesh, StlAsciiErrors) {
  expect_parse_error("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0\n", "e.stl",
                     MeshFormat::kStl, {"e.stl:4:", "malformed vertex"});
  expect_parse_error("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 zz\n", "e.stl",
                     MeshFormat::kStl, {"e.stl:4:", "malformed"});
  expect_parse_error("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0 0\n", "e.stl",
                     MeshFormat::kStl, {"e.stl:4:", "malformed vertex"});
  expect_parse_error(
      "solid x\n\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\n"
      "endfacet\nendsolid\n",
      "e.stl", MeshFormat::kStl, {"e.stl:3:", "facet with fewer than 3 vertices"});
  expect_parse_error(
      "solid x\nfacet\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\nvertex 0 1 0\n"
      "endloop\nendfacet\n",
      "e.stl", MeshFormat::kStl, {"e.stl:2:", "more than 3"});
  expect_parse_error("solid x\nfacet\nouter loop\nvertex nan 0 0\n", "e.stl", MeshFormat::kStl,
                     {"e.stl:4:", "non-finite"});
  expect_parse_error("solid x\nfacet\nwobble\n", "e.stl", MeshFormat::kStl,
                     {"e.stl:3:", "unexpected 'wobble'"});
  expect_parse_error("solid x\nendsolid x\n", "e.stl", MeshFormat::kStl, {"no faces"});
}

TEST(ReadMesh, StlBinaryWhoseHeaderStartsWithSolid) {
  const RawMesh mesh = parse_mesh(tetra_stl_binary("solid tetra facet"), "b.stl", MeshFormat::kStl);
  expect_valid(mesh);
  EXPECT_EQ(mesh.polygons.size(), 4u);
  ASSERT_EQ(mesh.points.size(), 4u);  // 12 corners welded
  EXPECT_EQ(mesh.points[0], Vec3(0, 0, 0));
  EXPECT_EQ(mesh.points[1], Vec3(0, 1, 0));
  EXPECT_EQ(mesh.points[2], Vec3(1, 0, 0));
  EXPECT_EQ(mesh.points[3], Vec3(0, 0, 1));
  EXPECT_EQ(mesh.polygons[1], (std::vector<int>{0, 2, 3}));
  // Detected from content too.
  EXPECT_EQ(parse_mesh(tetra_stl_binary("solid x"), "b").points.size(), 4u);
}

TEST(ReadMesh, StlBinaryTruncated) {
  const std::string full = tetra_stl_binary("binary");
  const InputError e =
      expect_parse_error(full.substr(0, 84 + 50 * 2 + 7), "t.stl", MeshFormat::kStl,
                         {"t.stl: ", "truncated binary STL: header says 4 triangles but the file "
                                     "holds only 2"});
  EXPECT_EQ(e.line(), 0);
  expect_parse_error(full.substr(0, 50), "t.stl", MeshFormat::kStl, {"truncated binary STL"});
  // A huge count in a small file.
  std::string huge = full;
  huge[80] = huge[81] = huge[82] = huge[83] = '\xff';
  expect_parse_error(huge, "t.stl", MeshFormat::kStl,
                     {"header says 4294967295 triangles but the file holds only 4"});
  // Trailing bytes after the triangles are tolerated.
  EXPECT_EQ(parse_mesh(full + "xx", "t.stl", MeshFormat::kStl).polygons.size(), 4u);
  // A non-finite corner.
  std::string nan = full;
  const float q = std::nanf("");
  std::memcpy(&nan[84 + 50 + 12 + 4], &q, 4);
  expect_parse_error(nan, "t.stl", MeshFormat::kStl, {"non-finite", "triangle 1"});
}

// --- robustness: cut and mutated inputs give a mesh or an InputError, nothing else -----------

void expect_mesh_or_input_error(const std::string& bytes, MeshFormat format) {
  try {
    expect_valid(parse_mesh(bytes, "fuzz", format));
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
  }
}

TEST(ReadMesh, CutAndMutatedInputsNeverCrash) {
  const std::vector<std::pair<std::string, MeshFormat>> seeds = {
      {kTetraObj, MeshFormat::kObj},
      {kTetraOff, MeshFormat::kOff},
      {kTetraPlyAscii, MeshFormat::kPly},
      {tetra_ply_binary(false), MeshFormat::kPly},
      {tetra_ply_binary(true), MeshFormat::kPly},
      {kTetraStlAscii, MeshFormat::kStl},
      {tetra_stl_binary("solid"), MeshFormat::kStl},
  };
  std::mt19937 rng(12345);
  for (const auto& [seed, format] : seeds) {
    for (std::size_t n = 0; n <= seed.size(); ++n) {
      expect_mesh_or_input_error(seed.substr(0, n), format);
      expect_mesh_or_input_error(seed.substr(0, n), MeshFormat::kUnknown);
    }
    for (int trial = 0; trial < 300; ++trial) {
      std::string bytes = seed;
      const int flips = 1 + static_cast<int>(rng() % 4);
      for (int k = 0; k < flips; ++k) bytes[rng() % bytes.size()] = static_cast<char>(rng());
      expect_mesh_or_input_error(bytes, format);
    }
  }
}

}  // namespace
