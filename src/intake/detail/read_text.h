// Shared scanning helpers of the mesh readers: lines, tokens, numbers and one-line error messages.
// Private to src/intake/read_mesh.cpp (header-only so that the src/intake/*.cpp glob suffices).
#pragma once

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>
#include <system_error>

#include "ropenet/core/errors.h"
#include "ropenet/core/mesh.h"

namespace ropenet::intake_detail {

/// Replaces control and non-ASCII bytes by '?' and shortens to `max_len`, so that text quoted from
/// a file can never break the one-line rule of error messages.
inline std::string printable(std::string_view text, std::size_t max_len = 40) {
  std::string out;
  const std::size_t n = std::min(text.size(), max_len);
  out.reserve(n + 3);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    out += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  }
  if (text.size() > max_len) out += "...";
  return out;
}

/// A token quoted for a message: 'abc'.
inline std::string quote(std::string_view token) { return "'" + printable(token) + "'"; }

/// The bytes being parsed and the file name used in messages.
struct Source {
  std::string_view bytes;
  std::string name;

  [[noreturn]] void fail(long line, const std::string& reason) const {
    throw InputError(name, line, reason);
  }
};

/// A file name safe for a one-line message: control characters become '?', the rest (UTF-8
/// included) is kept as given.
inline std::string message_name(std::string name) {
  for (char& c : name)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  return name;
}

inline bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }
inline bool is_space(char c) { return is_blank(c) || c == '\n'; }

inline bool only_whitespace(std::string_view text) {
  return std::all_of(text.begin(), text.end(), is_space);
}

/// Text without a leading UTF-8 byte order mark (some Windows tools write one).
inline std::string_view skip_bom(std::string_view text) {
  return text.substr(0, 3) == "\xEF\xBB\xBF" ? text.substr(3) : text;
}

inline std::string_view trim(std::string_view s) {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}

/// The part of a line before a '#' comment.
inline std::string_view strip_comment(std::string_view line) {
  const std::size_t hash = line.find('#');
  return hash == std::string_view::npos ? line : line.substr(0, hash);
}

inline char to_lower(char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); }

inline bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (to_lower(a[i]) != to_lower(b[i])) return false;
  return true;
}

inline bool istarts_with(std::string_view text, std::string_view prefix) {
  return text.size() >= prefix.size() && iequals(text.substr(0, prefix.size()), prefix);
}

/// Case-insensitive search for `word` anywhere in `text`.
inline bool icontains(std::string_view text, std::string_view word) {
  const auto it = std::search(text.begin(), text.end(), word.begin(), word.end(),
                              [](char a, char b) { return to_lower(a) == to_lower(b); });
  return it != text.end();
}

/// Splits off the next whitespace-separated token of `rest`; false when none is left.
inline bool next_token(std::string_view& rest, std::string_view& token) {
  std::size_t i = 0;
  while (i < rest.size() && is_space(rest[i])) ++i;
  std::size_t j = i;
  while (j < rest.size() && !is_space(rest[j])) ++j;
  token = rest.substr(i, j - i);
  rest.remove_prefix(j);
  return !token.empty();
}

/// Iterates over the lines of a buffer ('\n' separated, a trailing '\r' removed), counting them.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : rest_(text) {}

  bool next(std::string_view& line) {
    if (rest_.empty()) return false;
    const std::size_t end = rest_.find('\n');
    if (end == std::string_view::npos) {
      line = rest_;
      rest_ = {};
    } else {
      line = rest_.substr(0, end);
      rest_.remove_prefix(end + 1);
    }
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    ++line_;
    return true;
  }
  /// Number of the line last returned (1-based; 0 before the first).
  long line_number() const { return line_; }
  /// What follows the line last returned.
  std::string_view rest() const { return rest_; }

 private:
  std::string_view rest_;
  long line_ = 0;
};

/// Parses a whole token as a double (a leading '+' allowed; nan/inf accepted, the caller decides).
inline bool parse_double(std::string_view token, double& out) {
  if (!token.empty() && token.front() == '+') {
    token.remove_prefix(1);
    if (token.empty() || token.front() == '-' || token.front() == '+') return false;
  }
  const char* first = token.data();
  const char* last = first + token.size();
  const auto [ptr, ec] = std::from_chars(first, last, out);
  if (ptr != last) return false;
  if (ec == std::errc::result_out_of_range) {
    // from_chars leaves `out` unset on overflow and underflow; strtod tells them apart (±HUGE_VAL
    // or a tiny value). Tokens this long are not numbers we want anyway.
    char buffer[128];
    if (token.size() >= sizeof(buffer)) return false;
    std::memcpy(buffer, first, token.size());
    buffer[token.size()] = '\0';
    out = std::strtod(buffer, nullptr);
    return true;
  }
  return ec == std::errc();
}

enum class IntStatus { kOk, kMalformed, kOutOfRange };

/// Parses a whole token as a signed 64-bit integer (a leading '+' allowed).
inline IntStatus parse_int(std::string_view token, std::int64_t& out) {
  if (!token.empty() && token.front() == '+') {
    token.remove_prefix(1);
    if (token.empty() || token.front() == '-' || token.front() == '+') return IntStatus::kMalformed;
  }
  const char* first = token.data();
  const char* last = first + token.size();
  const auto [ptr, ec] = std::from_chars(first, last, out);
  if (ec == std::errc::result_out_of_range) return IntStatus::kOutOfRange;
  if (ec != std::errc() || ptr != last) return IntStatus::kMalformed;
  return IntStatus::kOk;
}

/// Reads the first three tokens of `rest` as a finite point; the rest of the line is ignored.
/// Returns an empty string on success, else the reason for an error message.
inline std::string parse_point(std::string_view rest, Vec3& p) {
  for (int k = 0; k < 3; ++k) {
    std::string_view token;
    if (!next_token(rest, token)) return "vertex with fewer than 3 coordinates";
    double value = 0;
    if (!parse_double(token, value)) return "malformed number " + quote(token);
    if (!std::isfinite(value)) return "non-finite coordinate " + quote(token);
    p[k] = value;
  }
  return {};
}

/// Largest vertex count a RawMesh can index with int.
constexpr std::int64_t kMaxVertices = 0x7fffffff;

}  // namespace ropenet::intake_detail
