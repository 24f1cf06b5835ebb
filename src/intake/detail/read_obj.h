// Wavefront OBJ reader: `v` positions and `f` polygons; every other statement is ignored.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "read_text.h"
#include "ropenet/intake/raw_mesh.h"

namespace ropenet::intake_detail {

class ObjReader {
 public:
  explicit ObjReader(const Source& src) : src_(src), lines_(src.bytes) {}

  RawMesh read() {
    reserve();
    std::string_view line;
    while (next_statement(line)) read_statement(line);
    // Positive indices may point forward (faces before their vertices); check them at the end.
    if (max_index_ > static_cast<std::int64_t>(mesh_.points.size()))
      src_.fail(max_index_line_, "vertex index " + std::to_string(max_index_) +
                                     " out of range (file has " +
                                     std::to_string(mesh_.points.size()) + " vertices)");
    return std::move(mesh_);
  }

 private:
  /// Counts lines starting with "v " and "f " (a cheap pass) to size the arrays once.
  void reserve() {
    std::size_t vertices = 0, faces = 0;
    const std::string_view b = src_.bytes;
    for (std::size_t i = 0; i + 1 < b.size();) {
      if (is_blank(b[i + 1])) {
        vertices += b[i] == 'v';
        faces += b[i] == 'f';
      }
      const std::size_t end = b.find('\n', i);
      if (end == std::string_view::npos) break;
      i = end + 1;
    }
    mesh_.points.reserve(vertices);
    mesh_.polygons.reserve(faces);
  }

  /// Next logical line (joining backslash continuations), without its comment.
  bool next_statement(std::string_view& line) {
    if (!lines_.next(line)) return false;
    line_ = lines_.line_number();
    if (!ends_with_backslash(line)) {
      line = strip_comment(line);
      return true;
    }
    joined_.clear();
    while (ends_with_backslash(line)) {
      line = trim(line);
      joined_.append(line.substr(0, line.size() - 1)).push_back(' ');
      if (!lines_.next(line)) line = {};
    }
    joined_.append(line);
    line = strip_comment(joined_);
    return true;
  }

  static bool ends_with_backslash(std::string_view line) {
    line = trim(line);
    return !line.empty() && line.back() == '\\';
  }

  void read_statement(std::string_view line) {
    std::string_view keyword;
    if (!next_token(line, keyword)) return;
    if (keyword == "v") {
      read_vertex(line);
    } else if (keyword == "f") {
      read_face(line);
    }
    // vt, vn, vp, l, p, o, g, s, usemtl, mtllib and anything unknown: not geometry we need.
  }

  void read_vertex(std::string_view rest) {
    Vec3 p;
    const std::string error = parse_point(rest, p);
    if (!error.empty()) src_.fail(line_, error);
    if (static_cast<std::int64_t>(mesh_.points.size()) >= kMaxVertices)
      src_.fail(line_, "too many vertices");
    mesh_.points.push_back(p);
  }

  void read_face(std::string_view rest) {
    face_.clear();
    std::string_view token;
    while (next_token(rest, token)) face_.push_back(resolve_index(token));
    if (face_.size() < 3) src_.fail(line_, "face with fewer than 3 vertices");
    mesh_.polygons.push_back(face_);
  }

  /// 0-based vertex of a face corner `v`, `v/t`, `v/t/n` or `v//n`; negative `v` counts back.
  int resolve_index(std::string_view token) {
    const std::string_view vertex = token.substr(0, token.find('/'));
    std::int64_t index = 0;
    const IntStatus status = parse_int(vertex, index);
    const auto count = static_cast<std::int64_t>(mesh_.points.size());
    if (status == IntStatus::kMalformed) src_.fail(line_, "malformed vertex index " + quote(token));
    if (status == IntStatus::kOutOfRange || index > kMaxVertices || index < -count) {
      src_.fail(line_, "vertex index " + printable(vertex) + " out of range (" +
                           std::to_string(count) + " vertices so far)");
    }
    if (index == 0) src_.fail(line_, "vertex index 0 is invalid (OBJ indices start at 1)");
    if (index < 0) return static_cast<int>(count + index);
    if (index > count && index > max_index_) {
      max_index_ = index;
      max_index_line_ = line_;
    }
    return static_cast<int>(index - 1);
  }

  const Source& src_;
  LineReader lines_;
  long line_ = 0;                   // first physical line of the current statement
  std::string joined_;              // a statement continued over several lines
  std::vector<int> face_;           // scratch
  std::int64_t max_index_ = 0;      // largest forward index seen, to check at the end
  long max_index_line_ = 0;
  RawMesh mesh_;
};

inline RawMesh parse_obj(const Source& src) { return ObjReader(src).read(); }

}  // namespace ropenet::intake_detail
