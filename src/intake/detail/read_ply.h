// PLY reader (format 1.0: ascii, binary_little_endian, binary_big_endian). Keeps x, y, z of the
// vertex element and the vertex_indices list of the face element; skips everything else.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "read_text.h"
#include "ropenet/intake/raw_mesh.h"

namespace ropenet::intake_detail {

enum class PlyFormat { kAscii, kBinaryLittleEndian, kBinaryBigEndian };

enum class PlyType { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kInt64, kUint64, kFloat32,
                     kFloat64 };

inline bool ply_type_from_name(std::string_view name, PlyType& type) {
  struct Entry {
    const char* name;
    PlyType type;
  };
  static const Entry kTable[] = {
      {"char", PlyType::kInt8},       {"int8", PlyType::kInt8},      {"uchar", PlyType::kUint8},
      {"uint8", PlyType::kUint8},     {"short", PlyType::kInt16},    {"int16", PlyType::kInt16},
      {"ushort", PlyType::kUint16},   {"uint16", PlyType::kUint16},  {"int", PlyType::kInt32},
      {"int32", PlyType::kInt32},     {"uint", PlyType::kUint32},    {"uint32", PlyType::kUint32},
      {"int64", PlyType::kInt64},     {"uint64", PlyType::kUint64},  {"float", PlyType::kFloat32},
      {"float32", PlyType::kFloat32}, {"double", PlyType::kFloat64}, {"float64", PlyType::kFloat64},
  };
  for (const Entry& e : kTable) {
    if (name == e.name) {
      type = e.type;
      return true;
    }
  }
  return false;
}

inline std::size_t ply_type_size(PlyType type) {
  switch (type) {
    case PlyType::kInt8:
    case PlyType::kUint8: return 1;
    case PlyType::kInt16:
    case PlyType::kUint16: return 2;
    case PlyType::kInt32:
    case PlyType::kUint32:
    case PlyType::kFloat32: return 4;
    default: return 8;
  }
}

struct PlyProperty {
  std::string name;
  bool is_list = false;
  PlyType count_type = PlyType::kUint8;  // lists only
  PlyType value_type = PlyType::kFloat32;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
  long line = 0;  // header line of "element ..."

  int find(std::string_view property) const {
    for (std::size_t k = 0; k < properties.size(); ++k)
      if (properties[k].name == property) return static_cast<int>(k);
    return -1;
  }
};

struct PlyHeader {
  PlyFormat format = PlyFormat::kAscii;
  std::vector<PlyElement> elements;
  std::size_t data_offset = 0;  // first byte after end_header's newline
  long data_line = 0;           // line number of that byte (ASCII data)
};

/// Which properties of an element we keep; -1 when none.
struct PlyRoles {
  int x = -1, y = -1, z = -1;  // vertex element
  int indices = -1;            // face element
};

/// A number for a message: integers without a fraction.
inline std::string number_text(double v) {
  if (std::isfinite(v) && v == std::floor(v) && std::fabs(v) < 1e15)
    return std::to_string(static_cast<long long>(v));
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%g", v);
  return buffer;
}

// --- header ----------------------------------------------------------------------------------

class PlyHeaderReader {
 public:
  explicit PlyHeaderReader(const Source& src) : src_(src), lines_(src.bytes) {}

  PlyHeader read() {
    std::string_view line;
    if (!lines_.next(line) || trim(line) != "ply")
      src_.fail(1, "not a PLY file (the first line must be 'ply')");
    while (lines_.next(line)) {
      if (read_line(line)) return finish();
    }
    src_.fail(lines_.line_number(), "missing end_header");
  }

 private:
  /// True at end_header.
  bool read_line(std::string_view line) {
    std::string_view rest = line, keyword;
    if (!next_token(rest, keyword)) return false;  // tolerate blank header lines
    if (keyword == "comment" || keyword == "obj_info") return false;
    if (keyword == "end_header") return true;
    if (keyword == "format") {
      read_format(rest);
    } else if (keyword == "element") {
      read_element(rest);
    } else if (keyword == "property") {
      if (header_.elements.empty()) fail("property before any element");
      header_.elements.back().properties.push_back(read_property(rest));
    } else {
      fail("unexpected PLY header line " + quote(line));
    }
    return false;
  }

  PlyHeader finish() {
    if (!have_format_) fail("end_header before any format line");
    header_.data_offset = src_.bytes.size() - lines_.rest().size();
    header_.data_line = lines_.line_number() + 1;
    return std::move(header_);
  }

  void read_format(std::string_view rest) {
    std::string_view kind, version, extra;
    if (!next_token(rest, kind) || !next_token(rest, version) || next_token(rest, extra))
      fail("bad format line (expected 'format ascii|binary_little_endian|binary_big_endian 1.0')");
    if (kind == "ascii") {
      header_.format = PlyFormat::kAscii;
    } else if (kind == "binary_little_endian") {
      header_.format = PlyFormat::kBinaryLittleEndian;
    } else if (kind == "binary_big_endian") {
      header_.format = PlyFormat::kBinaryBigEndian;
    } else {
      fail("bad format line: unknown PLY format " + quote(kind));
    }
    if (version != "1.0" && version != "1")
      fail("bad format line: unsupported PLY version " + quote(version));
    have_format_ = true;
  }

  void read_element(std::string_view rest) {
    std::string_view name, count_text, extra;
    if (!next_token(rest, name) || !next_token(rest, count_text) || next_token(rest, extra))
      fail("bad element line (expected 'element NAME COUNT')");
    std::int64_t count = 0;
    if (parse_int(count_text, count) != IntStatus::kOk || count < 0)
      fail("bad element count " + quote(count_text));
    PlyElement e;
    e.name = std::string(name);
    e.count = static_cast<std::uint64_t>(count);
    e.line = lines_.line_number();
    header_.elements.push_back(std::move(e));
  }

  PlyProperty read_property(std::string_view rest) {
    PlyProperty p;
    std::string_view type, name, extra;
    if (!next_token(rest, type)) fail("bad property line");
    if (type == "list") {
      std::string_view count_type;
      p.is_list = true;
      if (!next_token(rest, count_type) || !next_token(rest, type))
        fail("bad list property line (expected 'property list COUNT_TYPE TYPE NAME')");
      p.count_type = scalar_type(count_type);
    }
    p.value_type = scalar_type(type);
    if (!next_token(rest, name) || next_token(rest, extra))
      fail("bad property line (expected 'property TYPE NAME')");
    p.name = std::string(name);
    return p;
  }

  PlyType scalar_type(std::string_view name) const {
    PlyType type;
    if (!ply_type_from_name(name, type)) fail("unknown property type " + quote(name));
    return type;
  }

  [[noreturn]] void fail(const std::string& reason) const {
    src_.fail(lines_.line_number(), reason);
  }

  const Source& src_;
  LineReader lines_;
  PlyHeader header_;
  bool have_format_ = false;
};

/// x, y, z of a vertex element (all three required, scalars).
inline PlyRoles vertex_roles(const Source& src, const PlyElement& e) {
  PlyRoles roles;
  roles.x = e.find("x");
  roles.y = e.find("y");
  roles.z = e.find("z");
  if (roles.x < 0 || roles.y < 0 || roles.z < 0)
    src.fail(e.line, "vertex element lacks an x, y or z property");
  for (int k : {roles.x, roles.y, roles.z})
    if (e.properties[k].is_list) src.fail(e.line, "vertex coordinate is a list property");
  return roles;
}

/// The index list of a face element.
inline PlyRoles face_roles(const Source& src, const PlyElement& e) {
  PlyRoles roles;
  roles.indices = e.find("vertex_indices");
  if (roles.indices < 0) roles.indices = e.find("vertex_index");
  if (roles.indices < 0) src.fail(e.line, "face element has no vertex_indices list property");
  if (!e.properties[roles.indices].is_list)
    src.fail(e.line, "face property " + e.properties[roles.indices].name + " is not a list");
  return roles;
}

// --- data ------------------------------------------------------------------------------------

/// Binary data: every read is bounds-checked; messages give the element, item and byte offset.
class PlyBinaryInput {
 public:
  PlyBinaryInput(const Source& src, std::size_t offset, bool big_endian)
      : src_(src), pos_(offset), big_endian_(big_endian) {}

  void at(const PlyElement& e, std::uint64_t item) {
    element_ = &e;
    item_ = item;
  }

  double scalar(PlyType type) {
    const std::size_t size = ply_type_size(type);
    if (remaining() < size) fail_truncated();
    const auto* b = reinterpret_cast<const unsigned char*>(src_.bytes.data() + pos_);
    std::uint64_t bits = 0;
    for (std::size_t i = 0; i < size; ++i) bits = (bits << 8) | b[big_endian_ ? i : size - 1 - i];
    pos_ += size;
    return decode(type, bits);
  }

  void skip(PlyType type, std::uint64_t n) {
    if (!can_hold(n, type)) fail_truncated();
    pos_ += static_cast<std::size_t>(n) * ply_type_size(type);
  }

  bool can_hold(std::uint64_t n, PlyType type) const {
    return n <= remaining() / ply_type_size(type);
  }

  /// Upper bound on the items of `e` the remaining bytes can hold: lists at their shortest, the
  /// polygon list `kept` (if ≥ 0) with at least 3 indices.
  std::uint64_t max_items(const PlyElement& e, int kept = -1) const {
    std::size_t min_bytes = 0;
    for (int k = 0; k < static_cast<int>(e.properties.size()); ++k) {
      const PlyProperty& p = e.properties[k];
      min_bytes += ply_type_size(p.is_list ? p.count_type : p.value_type);
      if (k == kept) min_bytes += 3 * ply_type_size(p.value_type);
    }
    return remaining() / min_bytes;
  }

  [[noreturn]] void fail(const std::string& reason) const {
    src_.fail(0, reason + " (" + where() + ", byte offset " + std::to_string(pos_) + ")");
  }

  [[noreturn]] void fail_truncated() const {
    src_.fail(0, "truncated binary PLY: data ends in " + where() + " (byte offset " +
                     std::to_string(pos_) + ")");
  }

  [[noreturn]] void fail_too_many(const PlyElement& e, std::uint64_t fit) const {
    src_.fail(0, "truncated binary PLY: element '" + printable(e.name) + "' has " +
                     std::to_string(e.count) + " items but the remaining " +
                     std::to_string(remaining()) + " bytes hold at most " + std::to_string(fit));
  }

 private:
  std::size_t remaining() const { return src_.bytes.size() - pos_; }

  std::string where() const {
    return "element '" + printable(element_->name) + "' item " + std::to_string(item_) + " of " +
           std::to_string(element_->count);
  }

  static double decode(PlyType type, std::uint64_t bits) {
    switch (type) {
      case PlyType::kInt8: return static_cast<std::int8_t>(bits);
      case PlyType::kUint8: return static_cast<std::uint8_t>(bits);
      case PlyType::kInt16: return static_cast<std::int16_t>(bits);
      case PlyType::kUint16: return static_cast<std::uint16_t>(bits);
      case PlyType::kInt32: return static_cast<std::int32_t>(bits);
      case PlyType::kUint32: return static_cast<std::uint32_t>(bits);
      case PlyType::kInt64: return static_cast<double>(static_cast<std::int64_t>(bits));
      case PlyType::kUint64: return static_cast<double>(bits);
      case PlyType::kFloat32: {
        const auto word = static_cast<std::uint32_t>(bits);
        float f;
        std::memcpy(&f, &word, sizeof f);
        return f;
      }
      case PlyType::kFloat64: {
        double d;
        std::memcpy(&d, &bits, sizeof d);
        return d;
      }
    }
    return 0;
  }

  const Source& src_;
  std::size_t pos_;
  bool big_endian_;
  const PlyElement* element_ = nullptr;
  std::uint64_t item_ = 0;
};

/// ASCII data: whitespace-separated numbers; messages give the line.
class PlyAsciiInput {
 public:
  PlyAsciiInput(const Source& src, std::size_t offset, long line)
      : src_(src), pos_(offset), line_(line), token_line_(line) {}

  void at(const PlyElement& e, std::uint64_t item) {
    element_ = &e;
    item_ = item;
  }

  double scalar(PlyType /*type*/) {
    const std::string_view token = next();
    double value = 0;
    if (!parse_double(token, value)) fail("malformed number " + quote(token));
    return value;
  }

  void skip(PlyType /*type*/, std::uint64_t n) {
    for (std::uint64_t i = 0; i < n; ++i) next();
  }

  // Each value takes at least one character and one separator.
  bool can_hold(std::uint64_t n, PlyType /*type*/) const { return n <= (remaining() + 1) / 2; }

  std::uint64_t max_items(const PlyElement& e, int kept = -1) const {
    const std::size_t min_tokens = e.properties.size() + (kept >= 0 ? 3 : 0);
    return (remaining() + 1) / (2 * min_tokens);
  }

  [[noreturn]] void fail(const std::string& reason) const { src_.fail(token_line_, reason); }

  [[noreturn]] void fail_truncated() const {
    src_.fail(token_line_, "truncated: data ends in element '" + printable(element_->name) + "' item " +
                         std::to_string(item_) + " of " + std::to_string(element_->count));
  }

  [[noreturn]] void fail_too_many(const PlyElement& e, std::uint64_t fit) const {
    src_.fail(token_line_, "truncated: element '" + printable(e.name) + "' has " +
                         std::to_string(e.count) + " items but the remaining " +
                         std::to_string(remaining()) + " bytes hold at most " +
                         std::to_string(fit));
  }

 private:
  std::size_t remaining() const { return src_.bytes.size() - pos_; }

  std::string_view next() {
    const std::string_view b = src_.bytes;
    while (pos_ < b.size() && is_space(b[pos_])) {
      if (b[pos_] == '\n') ++line_;
      ++pos_;
    }
    const std::size_t start = pos_;
    while (pos_ < b.size() && !is_space(b[pos_])) ++pos_;
    if (pos_ == start) fail_truncated();
    token_line_ = line_;
    return b.substr(start, pos_ - start);
  }

  const Source& src_;
  std::size_t pos_;
  long line_;        // line at pos_
  long token_line_;  // line of the last token read: where messages point
  const PlyElement* element_ = nullptr;
  std::uint64_t item_ = 0;
};

/// Reads the elements in header order into a RawMesh.
template <class Input>
class PlyDataReader {
 public:
  PlyDataReader(Input& in, std::int64_t num_vertices) : in_(in), num_vertices_(num_vertices) {}

  void read_element(const PlyElement& e, const PlyRoles& roles) {
    if (e.properties.empty()) return;  // nothing to read, however large the count
    in_.at(e, 0);
    const std::uint64_t fit = in_.max_items(e, roles.indices);
    if (e.count > fit) in_.fail_too_many(e, fit);
    // Safe now: count is bounded by the bytes left.
    if (roles.x >= 0) mesh_.points.reserve(mesh_.points.size() + e.count);
    if (roles.indices >= 0) mesh_.polygons.reserve(mesh_.polygons.size() + e.count);
    for (std::uint64_t i = 0; i < e.count; ++i) {
      in_.at(e, i);
      read_item(e, roles);
    }
  }

  RawMesh take() { return std::move(mesh_); }

 private:
  void read_item(const PlyElement& e, const PlyRoles& roles) {
    Vec3 p = Vec3::Zero();
    for (int k = 0; k < static_cast<int>(e.properties.size()); ++k) {
      const PlyProperty& prop = e.properties[k];
      if (prop.is_list) {
        read_list(prop, k == roles.indices);
        continue;
      }
      const double v = in_.scalar(prop.value_type);
      if (k == roles.x) p.x() = v;
      if (k == roles.y) p.y() = v;
      if (k == roles.z) p.z() = v;
    }
    if (roles.x < 0) return;
    if (!p.allFinite()) in_.fail("non-finite coordinate");
    mesh_.points.push_back(p);
  }

  void read_list(const PlyProperty& prop, bool keep) {
    const double count = in_.scalar(prop.count_type);
    if (!(count >= 0 && count <= 4294967295.0 && count == std::floor(count)))
      in_.fail("bad list length " + number_text(count));
    const auto n = static_cast<std::uint64_t>(count);
    if (!in_.can_hold(n, prop.value_type)) in_.fail_truncated();
    if (!keep) {
      in_.skip(prop.value_type, n);
      return;
    }
    if (n < 3) in_.fail("face with fewer than 3 vertices");
    std::vector<int> face;
    face.reserve(static_cast<std::size_t>(n));
    for (std::uint64_t j = 0; j < n; ++j) face.push_back(vertex_index(in_.scalar(prop.value_type)));
    mesh_.polygons.push_back(std::move(face));
  }

  int vertex_index(double v) const {
    if (!(v >= 0 && v < static_cast<double>(num_vertices_) && v == std::floor(v)))
      in_.fail("vertex index " + number_text(v) + " out of range (" +
               std::to_string(num_vertices_) + " vertices)");
    return static_cast<int>(v);
  }

  Input& in_;
  std::int64_t num_vertices_;
  RawMesh mesh_;
};

template <class Input>
RawMesh read_ply_data(const Source& src, const PlyHeader& header, Input& in) {
  const PlyElement* vertex = nullptr;
  const PlyElement* face = nullptr;
  for (const PlyElement& e : header.elements) {
    if (e.name == "vertex" && !vertex) vertex = &e;
    if (e.name == "face" && !face) face = &e;
  }
  // Roles are checked before any data is read, so header mistakes are reported first.
  const PlyRoles vroles = vertex ? vertex_roles(src, *vertex) : PlyRoles{};
  const PlyRoles froles = face ? face_roles(src, *face) : PlyRoles{};
  const std::uint64_t num_vertices = vertex ? vertex->count : 0;
  if (num_vertices > static_cast<std::uint64_t>(kMaxVertices)) {
    // Usually a bogus count in a short file: say "truncated" when the data cannot hold them.
    in.at(*vertex, 0);
    const std::uint64_t fit = in.max_items(*vertex);
    if (num_vertices > fit) in.fail_too_many(*vertex, fit);
    src.fail(vertex->line, "too many vertices");
  }
  PlyDataReader<Input> reader(in, static_cast<std::int64_t>(num_vertices));
  for (const PlyElement& e : header.elements) {
    const PlyRoles& roles = &e == vertex ? vroles : &e == face ? froles : PlyRoles{};
    reader.read_element(e, roles);
  }
  return reader.take();
}

inline RawMesh parse_ply(const Source& src) {
  const PlyHeader header = PlyHeaderReader(src).read();
  if (header.format == PlyFormat::kAscii) {
    PlyAsciiInput in(src, header.data_offset, header.data_line);
    return read_ply_data(src, header, in);
  }
  PlyBinaryInput in(src, header.data_offset, header.format == PlyFormat::kBinaryBigEndian);
  return read_ply_data(src, header, in);
}

}  // namespace ropenet::intake_detail
