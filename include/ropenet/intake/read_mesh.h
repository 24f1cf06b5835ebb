// Mesh file readers: OBJ, OFF, PLY (ASCII, binary little/big endian), STL (ASCII, binary).
// Our own parsers, so that every refusal names the file, the line where that applies, and the
// reason (DESIGN §3 "Intake"). They return a polygon soup; cleaning and repair come after.
#pragma once

#include <string>
#include <vector>

#include "ropenet/intake/raw_mesh.h"

namespace ropenet {

enum class MeshFormat { kUnknown, kObj, kOff, kPly, kStl };

/// Format from the file name's extension (case-insensitive), else kUnknown.
MeshFormat format_from_extension(const std::string& path);
/// Format from the first bytes (OFF/ply/solid magic, or the binary STL size rule).
MeshFormat format_from_content(const std::string& bytes);

/// Reads a mesh file. Throws InputError("FILE:LINE: reason") for: missing or unreadable file,
/// empty file, unknown format, no faces, non-finite coordinates, index out of range, face with
/// fewer than 3 vertices, truncated binary STL/PLY, malformed numbers or headers.
RawMesh read_mesh(const std::string& path);

/// Parses the bytes of a mesh file; `name` is used in error messages. `format` kUnknown means
/// "detect from content". This is the entry point for fuzzing.
RawMesh parse_mesh(const std::string& bytes, const std::string& name,
                   MeshFormat format = MeshFormat::kUnknown);

}  // namespace ropenet
