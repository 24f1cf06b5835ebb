// STL reader (ASCII and binary). STL stores every triangle with its own corners; corners with
// bit-identical coordinates are welded so that a closed STL gives a closed mesh.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "read_text.h"
#include "ropenet/intake/raw_mesh.h"

namespace ropenet::intake_detail {

constexpr std::size_t kStlHeaderBytes = 84;  // 80-byte header + uint32 triangle count
constexpr std::size_t kStlTriangleBytes = 50;

inline std::uint32_t read_u32_le(const char* p) {
  const auto* b = reinterpret_cast<const unsigned char*>(p);
  return std::uint32_t(b[0]) | std::uint32_t(b[1]) << 8 | std::uint32_t(b[2]) << 16 |
         std::uint32_t(b[3]) << 24;
}

inline float read_f32_le(const char* p) {
  const std::uint32_t bits = read_u32_le(p);
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

/// Triangle count of a binary header (0 if the file is shorter than the header).
inline std::uint64_t stl_binary_count(std::string_view bytes) {
  return bytes.size() < kStlHeaderBytes ? 0 : read_u32_le(bytes.data() + 80);
}

/// The binary size rule: exactly 84 + 50·count bytes.
inline bool stl_binary_size_matches(std::string_view bytes) {
  return bytes.size() >= kStlHeaderBytes &&
         bytes.size() == kStlHeaderBytes + kStlTriangleBytes * stl_binary_count(bytes);
}

/// Starts with "solid" (after optional whitespace) and contains "facet" (or, for a solid with no
/// facets at all, "endsolid").
inline bool stl_looks_ascii(std::string_view bytes) {
  std::size_t i = 0;
  while (i < bytes.size() && is_space(bytes[i])) ++i;
  const std::string_view text = bytes.substr(i);
  if (!istarts_with(text, "solid")) return false;
  if (text.size() > 5 && !is_space(text[5])) return false;
  return icontains(text, "facet") || icontains(text, "endsolid");
}

/// Welds points with bit-identical coordinates, keeping first-seen order.
class StlWelder {
 public:
  explicit StlWelder(std::vector<Vec3>& points) : points_(points) {}

  void reserve(std::size_t corners) { index_.reserve(corners); }

  int add(Vec3 p) {
    p += Vec3::Zero();  // -0.0 + 0.0 == +0.0: a signed zero must not keep two corners apart
    Key key;
    std::memcpy(key.bits.data(), p.data(), sizeof key.bits);
    const auto [it, inserted] = index_.emplace(key, static_cast<int>(points_.size()));
    if (inserted) points_.push_back(p);
    return it->second;
  }

 private:
  struct Key {
    std::array<std::uint64_t, 3> bits;
    bool operator==(const Key& o) const { return bits == o.bits; }
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      std::uint64_t h = 0x9E3779B97F4A7C15ull;
      for (std::uint64_t b : k.bits) h = (h ^ b) * 0xBF58476D1CE4E5B9ull, h ^= h >> 29;
      return static_cast<std::size_t>(h);
    }
  };
  std::vector<Vec3>& points_;
  std::unordered_map<Key, int, KeyHash> index_;
};

/// Binary STL: header, count, then per triangle a normal, three corners and 2 attribute bytes.
inline RawMesh parse_stl_binary(const Source& src) {
  const std::string_view bytes = src.bytes;
  const std::uint64_t count = stl_binary_count(bytes);
  if (bytes.size() < kStlHeaderBytes)
    src.fail(0, "truncated binary STL: the file holds " + std::to_string(bytes.size()) +
                    " bytes, less than the 84-byte header");
  const std::uint64_t holds = (bytes.size() - kStlHeaderBytes) / kStlTriangleBytes;
  if (count > holds)
    src.fail(0, "truncated binary STL: header says " + std::to_string(count) +
                    " triangles but the file holds only " + std::to_string(holds));
  if (3 * count > static_cast<std::uint64_t>(kMaxVertices)) src.fail(0, "too many triangles");
  RawMesh mesh;
  StlWelder welder(mesh.points);
  welder.reserve(static_cast<std::size_t>(count));  // a closed mesh has about count/2 points
  mesh.polygons.reserve(static_cast<std::size_t>(count));
  for (std::uint64_t t = 0; t < count; ++t) {
    const std::size_t offset = kStlHeaderBytes + kStlTriangleBytes * t;
    const char* corner = bytes.data() + offset + 12;  // skip the normal
    std::vector<int> tri(3);
    for (int k = 0; k < 3; ++k, corner += 12) {
      const Vec3 p(read_f32_le(corner), read_f32_le(corner + 4), read_f32_le(corner + 8));
      if (!p.allFinite())
        src.fail(0, "non-finite coordinate in triangle " + std::to_string(t) + " (byte offset " +
                        std::to_string(corner - bytes.data()) + ")");
      tri[k] = welder.add(p);
    }
    mesh.polygons.push_back(std::move(tri));
  }
  return mesh;
}

/// ASCII STL: solid / facet [normal n n n] / outer loop / vertex x y z ×3 / endloop / endfacet /
/// endsolid. Line-oriented; keywords are case-insensitive; normals are not needed.
class StlAsciiReader {
 public:
  explicit StlAsciiReader(Source src)
      : src_(std::move(src)), lines_(src_.bytes), welder_(mesh_.points) {}

  RawMesh read() {
    std::string_view line;
    while (lines_.next(line)) read_line(line);
    close_facet();  // a last facet without endfacet is accepted if it has its 3 corners
    return std::move(mesh_);
  }

 private:
  void read_line(std::string_view line) {
    std::string_view rest = line, keyword;
    if (!next_token(rest, keyword)) return;
    if (iequals(keyword, "facet")) {
      close_facet();
      in_facet_ = true;
      corners_ = 0;
      facet_line_ = lines_.line_number();
    } else if (iequals(keyword, "vertex")) {
      read_vertex(rest);
    } else if (iequals(keyword, "endfacet") || iequals(keyword, "solid") ||
               iequals(keyword, "endsolid")) {
      close_facet();
    } else if (!iequals(keyword, "outer") && !iequals(keyword, "endloop")) {
      src_.fail(lines_.line_number(), "unexpected " + quote(keyword) + " in ASCII STL");
    }
  }

  void read_vertex(std::string_view rest) {
    const long line = lines_.line_number();
    if (!in_facet_) src_.fail(line, "vertex outside a facet");
    Vec3 p;
    std::string error = parse_point(rest, p);
    std::string_view token;
    for (int k = 0; k < 4 && next_token(rest, token); ++k)
      if (k == 3 && error.empty()) error = "more than 3 coordinates";
    if (!error.empty())
      src_.fail(line, error.rfind("vertex", 0) == 0 ? "malformed " + error
                                                    : "malformed vertex: " + error);
    if (corners_ < 3) corner_[corners_] = p;
    if (corners_ < 4) ++corners_;  // 4 stands for "more than 3"
  }

  void close_facet() {
    if (!in_facet_) return;
    in_facet_ = false;
    if (corners_ != 3)
      src_.fail(facet_line_, corners_ < 3 ? "facet with fewer than 3 vertices"
                                          : "facet with more than 3 vertices");
    std::vector<int> tri(3);
    for (int k = 0; k < 3; ++k) tri[k] = welder_.add(corner_[k]);
    mesh_.polygons.push_back(std::move(tri));
  }

  const Source src_;
  LineReader lines_;
  RawMesh mesh_;
  StlWelder welder_;
  bool in_facet_ = false;
  long facet_line_ = 0;
  int corners_ = 0;
  Vec3 corner_[3];
};

/// Binary when the size rule holds (even if the header starts with "solid"), else ASCII when it
/// looks like ASCII, else binary (which then explains why it is not).
inline RawMesh parse_stl(const Source& src) {
  const std::string_view text = skip_bom(src.bytes);
  if (stl_binary_size_matches(src.bytes) || !stl_looks_ascii(text)) return parse_stl_binary(src);
  return StlAsciiReader(Source{text, src.name}).read();
}

}  // namespace ropenet::intake_detail
