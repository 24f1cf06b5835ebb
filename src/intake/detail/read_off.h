// OFF reader (Geomview Object File Format, ASCII): [ST][C][N][4][n]OFF header, counts, then one
// vertex per line and one polygon per line; colours, normals and texture coordinates are ignored.
#pragma once

#include <algorithm>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "read_text.h"
#include "ropenet/intake/raw_mesh.h"

namespace ropenet::intake_detail {

/// What the OFF keyword at the start of a token says.
struct OffKeyword {
  bool matched = false;
  bool four_d = false;     // "4OFF": 4D points
  bool n_dim = false;      // "nOFF": dimension given in the file
  std::size_t length = 0;  // characters of the token that belong to the keyword
};

/// Matches [ST][C][N][4][n]OFF at the start of `token` (whatever follows is not examined).
inline OffKeyword match_off_keyword(std::string_view token) {
  OffKeyword k;
  std::size_t i = 0;
  auto take = [&](std::string_view prefix) {
    if (token.substr(i, prefix.size()) != prefix) return false;
    i += prefix.size();
    return true;
  };
  take("ST");
  take("C");
  take("N");
  k.four_d = take("4");
  k.n_dim = take("n");
  if (!take("OFF")) return k;
  k.matched = true;
  k.length = i;
  return k;
}

/// True when the first non-comment line of `bytes` starts with an OFF keyword standing alone or
/// followed directly by the counts ("OFF8 6 12").
inline bool looks_like_off(std::string_view bytes) {
  LineReader lines(bytes);
  std::string_view line, token;
  while (lines.next(line)) {
    line = strip_comment(line);
    if (!next_token(line, token)) continue;
    const OffKeyword k = match_off_keyword(token);
    if (!k.matched) return false;
    const std::string_view after = token.substr(k.length);
    return after.empty() || std::isdigit(static_cast<unsigned char>(after.front()));
  }
  return false;
}

class OffReader {
 public:
  explicit OffReader(const Source& src) : src_(src), lines_(src.bytes) {}

  RawMesh read() {
    std::string_view line;
    if (!next_content_line(line)) return std::move(mesh_);  // only comments: "no faces"
    read_header(line);
    read_vertices();
    read_faces();
    return std::move(mesh_);
  }

 private:
  /// Next line with something left once its comment is removed.
  bool next_content_line(std::string_view& line) {
    while (lines_.next(line)) {
      line = trim(strip_comment(line));
      if (!line.empty()) return true;
    }
    return false;
  }

  void read_header(std::string_view line) {
    std::string_view rest = line, token;
    next_token(rest, token);
    const OffKeyword k = match_off_keyword(token);
    if (k.matched) {
      if (k.four_d) src_.fail(lines_.line_number(), "4D OFF (4OFF) is not supported");
      if (k.n_dim) src_.fail(lines_.line_number(), "nOFF (n-dimensional OFF) is not supported");
      // The counts may be glued to the keyword ("OFF8 6 12") or follow on the same line.
      rest = line.substr(static_cast<std::size_t>(token.data() - line.data()) + k.length);
      std::string_view next;
      std::string_view peek = rest;
      if (next_token(peek, next) && iequals(next, "BINARY"))
        src_.fail(lines_.line_number(), "binary OFF is not supported (convert it to ASCII OFF)");
      if (trim(rest).empty() && !next_content_line(rest))
        src_.fail(lines_.line_number(), "missing vertex and face counts after OFF");
    } else {
      std::int64_t ignored = 0;
      if (parse_int(token, ignored) != IntStatus::kOk)
        src_.fail(lines_.line_number(), "expected an OFF header, found " + quote(token));
      rest = line;  // no keyword: a bare OFF body starting with the counts
    }
    read_counts(rest);
  }

  void read_counts(std::string_view rest) {
    std::int64_t counts[2] = {0, 0};
    for (std::int64_t& count : counts) {
      std::string_view token;
      if (!next_token(rest, token))
        src_.fail(lines_.line_number(), "expected vertex and face counts");
      if (parse_int(token, count) != IntStatus::kOk || count < 0)
        src_.fail(lines_.line_number(), "malformed count " + quote(token));
    }
    // The edge count, if any, is not needed.
    num_vertices_ = counts[0];
    num_faces_ = counts[1];
  }

  /// Reserve no more items than the remaining bytes can hold (`min_bytes` each), so that a
  /// bogus count in a small file cannot make us allocate gigabytes.
  std::size_t affordable(std::int64_t count, std::size_t min_bytes) const {
    const std::size_t fit = lines_.rest().size() / min_bytes + 1;
    return std::min(static_cast<std::size_t>(count), fit);
  }

  void read_vertices() {
    mesh_.points.reserve(affordable(num_vertices_, 6));  // "0 0 0\n"
    std::string_view line;
    for (std::int64_t i = 0; i < num_vertices_; ++i) {
      if (!next_content_line(line))
        src_.fail(0, "truncated: expected " + std::to_string(num_vertices_) +
                         " vertices, found " + std::to_string(i));
      if (i >= kMaxVertices) src_.fail(lines_.line_number(), "too many vertices");
      Vec3 p;
      const std::string error = parse_point(line, p);
      if (!error.empty()) src_.fail(lines_.line_number(), error);
      mesh_.points.push_back(p);
    }
  }

  void read_faces() {
    mesh_.polygons.reserve(affordable(num_faces_, 8));  // "3 0 0 0\n"
    std::string_view line;
    for (std::int64_t i = 0; i < num_faces_; ++i) {
      if (!next_content_line(line))
        src_.fail(0, "truncated: expected " + std::to_string(num_faces_) + " faces, found " +
                         std::to_string(i));
      read_face(line);
    }
  }

  void read_face(std::string_view rest) {
    const long line = lines_.line_number();
    std::string_view token;
    next_token(rest, token);
    std::int64_t n = 0;
    if (parse_int(token, n) != IntStatus::kOk) src_.fail(line, "malformed vertex count " + quote(token));
    if (n < 3) src_.fail(line, "face with fewer than 3 vertices");
    std::vector<int> face;
    face.reserve(std::min<std::size_t>(static_cast<std::size_t>(n), rest.size() / 2 + 1));
    for (std::int64_t k = 0; k < n; ++k) {
      if (!next_token(rest, token))
        src_.fail(line, "face has only " + std::to_string(k) + " of its " + std::to_string(n) +
                            " vertex indices");
      face.push_back(vertex_index(token, line));
    }
    // Anything after the indices is a face colour: ignored.
    mesh_.polygons.push_back(std::move(face));
  }

  int vertex_index(std::string_view token, long line) const {
    std::int64_t index = 0;
    const IntStatus status = parse_int(token, index);
    if (status == IntStatus::kMalformed) src_.fail(line, "malformed vertex index " + quote(token));
    if (status == IntStatus::kOutOfRange || index < 0 || index >= num_vertices_)
      src_.fail(line, "vertex index " + printable(token) + " out of range (" +
                          std::to_string(num_vertices_) + " vertices)");
    return static_cast<int>(index);
  }

  const Source& src_;
  LineReader lines_;
  std::int64_t num_vertices_ = 0;
  std::int64_t num_faces_ = 0;
  RawMesh mesh_;
};

inline RawMesh parse_off(const Source& src) { return OffReader(src).read(); }

}  // namespace ropenet::intake_detail
