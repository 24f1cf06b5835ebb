// Mesh file intake: format choice (extension, then content) and the OBJ/OFF/PLY/STL readers.
#include "ropenet/intake/read_mesh.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string_view>
#include <system_error>

#include "detail/read_obj.h"
#include "detail/read_off.h"
#include "detail/read_ply.h"
#include "detail/read_stl.h"
#include "detail/read_text.h"

namespace ropenet {
namespace {

using namespace intake_detail;

/// True when the first statement of `bytes` (after blank and comment lines) is an OBJ keyword.
bool looks_like_obj(std::string_view bytes) {
  static const std::string_view kKeywords[] = {"v", "vt", "vn", "vp", "f", "l", "p",
                                               "o", "g", "s", "mtllib", "usemtl"};
  LineReader lines(bytes);
  std::string_view line, keyword;
  while (lines.next(line)) {
    line = strip_comment(line);
    if (!next_token(line, keyword)) continue;
    for (std::string_view k : kKeywords)
      if (keyword == k) return true;
    return false;
  }
  return false;
}

bool looks_like_ply(std::string_view bytes) {
  std::size_t i = 0;
  while (i < bytes.size() && is_space(bytes[i])) ++i;
  const std::string_view text = bytes.substr(i);
  return text.substr(0, 3) == "ply" && (text.size() == 3 || text[3] == '\n' || text[3] == '\r');
}

const char* format_name(MeshFormat format) {
  switch (format) {
    case MeshFormat::kObj: return "obj";
    case MeshFormat::kOff: return "off";
    case MeshFormat::kPly: return "ply";
    case MeshFormat::kStl: return "stl";
    default: return "";
  }
}

std::string read_whole_file(const std::string& path, const std::string& name) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (std::filesystem::is_directory(status))
    throw InputError(name, 0, "is a directory, not a mesh file");
  // Devices such as /dev/zero would never end; pipes and regular files are fine.
  if (std::filesystem::is_character_file(status) || std::filesystem::is_block_file(status))
    throw InputError(name, 0, "not a regular file");
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw InputError(name, 0, err ? std::string("cannot open file (") + std::strerror(err) + ")"
                                  : std::string("cannot open file"));
  }
  std::string bytes;
  // One read of the announced size when the stream can tell it (regular files), then whatever
  // else there is (pipes, or a file that grew meanwhile).
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0, std::ios::beg);
  if (size > 0 && in) {
    bytes.resize(static_cast<std::size_t>(size));
    in.read(bytes.data(), size);
    bytes.resize(static_cast<std::size_t>(in.gcount()));
  }
  in.clear(in.rdstate() & std::ios::badbit);
  char buffer[1 << 14];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0)
    bytes.append(buffer, static_cast<std::size_t>(in.gcount()));
  if (in.bad()) throw InputError(name, 0, "cannot read file");
  return bytes;
}

}  // namespace

MeshFormat format_from_extension(const std::string& path) {
  const std::size_t slash = path.find_last_of("/\\");
  const std::size_t dot = path.rfind('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
    return MeshFormat::kUnknown;
  const std::string_view ext = std::string_view(path).substr(dot + 1);
  if (iequals(ext, "obj")) return MeshFormat::kObj;
  if (iequals(ext, "off")) return MeshFormat::kOff;
  if (iequals(ext, "ply")) return MeshFormat::kPly;
  if (iequals(ext, "stl")) return MeshFormat::kStl;
  return MeshFormat::kUnknown;
}

MeshFormat format_from_content(const std::string& bytes) {
  const std::string_view text = skip_bom(bytes);
  if (looks_like_ply(text)) return MeshFormat::kPly;
  if (looks_like_off(text)) return MeshFormat::kOff;
  if (stl_binary_size_matches(bytes) || stl_looks_ascii(text)) return MeshFormat::kStl;
  if (looks_like_obj(text)) return MeshFormat::kObj;
  return MeshFormat::kUnknown;
}

RawMesh read_mesh(const std::string& path) {
  const std::string name = message_name(path);
  const std::string bytes = read_whole_file(path, name);
  return parse_mesh(bytes, path, format_from_extension(path));
}

RawMesh parse_mesh(const std::string& bytes, const std::string& name, MeshFormat format) {
  const Source src{bytes, message_name(name)};
  if (only_whitespace(bytes)) src.fail(0, "empty file");
  if (format == MeshFormat::kUnknown) format = format_from_content(bytes);
  // Binary STL headers are arbitrary bytes; the text formats may start with a byte order mark.
  const Source text{skip_bom(bytes), src.name};
  RawMesh mesh;
  switch (format) {
    case MeshFormat::kObj: mesh = parse_obj(text); break;
    case MeshFormat::kOff: mesh = parse_off(text); break;
    case MeshFormat::kPly: mesh = parse_ply(text); break;
    case MeshFormat::kStl: mesh = parse_stl(src); break;
    default: src.fail(0, "unknown format (expected .obj, .off, .ply or .stl)");
  }
  if (mesh.polygons.empty()) src.fail(0, "no faces");
  mesh.format = format_name(format);
  return mesh;
}

}  // namespace ropenet
