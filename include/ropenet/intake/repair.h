// From a polygon soup to a closed, oriented, 2-manifold surface without self-intersections:
// weld, triangulate, check; keep what is already good, wrap the rest in a watertight envelope
// (CGAL alpha_wrap_3), which is what a rope sees anyway (DESIGN §3 "Intake").
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "ropenet/core/mesh.h"
#include "ropenet/intake/raw_mesh.h"

namespace ropenet {

/// A triangle soup after cleaning: exact duplicate positions welded, polygons triangulated,
/// faces with a repeated vertex dropped, unreferenced vertices dropped.
struct CleanSoup {
  std::vector<Vec3> points;
  std::vector<std::array<int, 3>> triangles;
  int welded_vertices = 0;        ///< vertices merged into an earlier one at the same position
  int unreferenced_vertices = 0;  ///< vertices no face uses (dropped)
  int polygons_triangulated = 0;  ///< faces with more than 3 corners
  int dropped_faces = 0;          ///< faces with a repeated vertex (after welding)
};
CleanSoup clean_soup(const RawMesh& raw);

/// Ear-clipping triangulation of one polygon (indices into `points`) in its best-fit plane;
/// falls back to a fan when the polygon is not simple. Returns n − 2 triangles.
std::vector<std::array<int, 3>> triangulate_polygon(const std::vector<Vec3>& points,
                                                    const std::vector<int>& polygon);

/// What is wrong with a soup as a solid's surface.
struct SurfaceCheck {
  int boundary_edges = 0;        ///< edges with one face
  int nonmanifold_edges = 0;     ///< edges with more than two faces
  int nonmanifold_vertices = 0;  ///< vertices whose faces form more than one fan
  int misoriented_edges = 0;     ///< two faces running a shared edge the same way
  int components = 0;            ///< connected pieces (through edges)
  bool orientable = true;        ///< a consistent orientation exists (checked when manifold)
  bool self_intersecting = false;///< checked only when closed, manifold and orientable
  double signed_volume = 0;      ///< of the consistently oriented surface, when closed

  bool closed_manifold() const {
    return boundary_edges == 0 && nonmanifold_edges == 0 && nonmanifold_vertices == 0;
  }
  /// Kept as it is (up to reorientation)?
  bool usable() const {
    return closed_manifold() && orientable && components == 1 && !self_intersecting;
  }
  /// One human-readable phrase per problem, e.g. "open (12 boundary edges)".
  std::vector<std::string> problems() const;
};
/// Topology checks on a cleaned soup; self-intersection (CGAL) only when the rest passes.
SurfaceCheck check_surface(const CleanSoup& soup);

struct RepairOptions {
  /// Alpha of the wrap as a fraction of the largest box side (the unit frame): holes narrower
  /// than about twice this are closed. 0.01 = 1 cm on a 1 m object.
  double alpha_unit = 0.01;
  /// Distance of the envelope outside the input, unit frame.
  double offset_unit = 0.005;
  /// The wrap's face count grows as area / alpha² (measured: about 1.3·A/α² in the unit
  /// frame) and its time with it, so alpha is raised for inputs of large area (sheets, soups)
  /// until the envelope would have at most this many faces; remeshing follows anyway.
  int max_wrap_faces = 60000;
  /// --envelope SIZE: wrap even a good surface, with this alpha (unit frame).
  std::optional<double> forced_alpha_unit;
};

struct RepairResult {
  TriMesh mesh;                      ///< closed, outward-oriented 2-manifold, model units
  std::string repair = "none";       ///< "none", "reoriented" or "wrapped"
  std::vector<std::string> reasons;  ///< why it was repaired (problems of the input)
  double alpha = 0, offset = 0;      ///< wrap parameters used, model units (0 if not wrapped)
  SurfaceCheck check;                ///< of the input
  CleanSoup soup;                    ///< the cleaned input (kept for containment checks)
};
RepairResult repair_surface(const RawMesh& raw, const RepairOptions& options = {});

}  // namespace ropenet
