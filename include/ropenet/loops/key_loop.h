// One key loop as plain data — a closed curve on the surface, where it came from, the faces on
// each side — the options of the key-loop stage, and the geometry that makes loops (plane
// sections, making a loop from a curve, cutting the surface along loops). Shared by the key-loop
// stage's steps (src/loops/) and the hoist's reinforcement loops.
#pragma once

#include <vector>

#include "ropenet/core/mesh.h"
#include "ropenet/core/surface_curve.h"
#include "ropenet/loops/sdf_segmentation.h"

namespace ropenet {

enum class LoopSource { kSdf, kFallback, kReinforcement };
const char* loop_source_name(LoopSource source);

struct KeyLoop {
  SurfaceCurve curve;            ///< closed curve on the surface (unit frame)
  LoopSource source = LoopSource::kSdf;
  double length = 0;             ///< unit frame
  std::vector<int> left_faces;   ///< faces beside the loop on its left (outward normal × tangent)
  std::vector<int> right_faces;  ///< faces beside the loop on its right
};

struct FallbackOptions {
  bool enabled = true;
  /// A part bounded by a single loop (a cap) holding more than this share of the surface is
  /// "free": 4–6 curves from one loop cannot hold most of the object.
  double cap_area_fraction = 0.5;
  /// A cross-section is a waist when its length is at most this ratio of the longest section
  /// on either side of it along the same axis.
  double waist_ratio = 0.85;
  int sections_per_axis = 41;    ///< candidate plane positions along each principal axis
  int max_rounds = 8;            ///< rounds of "cut, find free parts, add loops"
  /// Only rule R1 (the cross-sections around the principal axes), whatever loops there are:
  /// the cage the repair makes a net of where the nets around the key loops slide.
  bool principal_sections_only = false;
};

/// Knot sizes of rope a key loop needs at least: two knots, each two knot sizes from the other
/// along both arcs between them.
constexpr double kLoopKnotRoom = 4;

struct KeyLoopsOptions {
  SdfOptions sdf;
  SegmentationOptions segmentation;
  double min_length = 0.005;     ///< paper §4.1: shorter loops are noise (unit frame)
  /// The knot's size (unit frame; 0: not known). A key loop must have room for two knots two
  /// knot sizes apart, so none shorter than kLoopKnotRoom knot sizes is made: a plane section
  /// round one bar of a perforated or lattice part (a loop a knot could not sit on) is not a
  /// key loop.
  double knot_size = 0;
  /// Drop segmentation loops around bumps (they cut off a small piece that hardly stands out).
  bool drop_bump_loops = true;
  /// Replace near-planar segmentation loops (zig-zagging along edges) by their plane section.
  bool planar_sdf_loops = true;
  FallbackOptions fallback;
};

/// A key loop from a closed surface curve: its length and the faces on each side (also used by
/// the hoist stage's reinforcement loops).
KeyLoop make_key_loop(const TriMesh& mesh, const MeshAdjacency& adj, SurfaceCurve curve, LoopSource source);

/// Closed cross-sections of the mesh by the plane {p : normal·p = offset}, oriented so the
/// side normal·p > offset lies on their left.
std::vector<SurfaceCurve> plane_sections(const TriMesh& mesh, const MeshAdjacency& adj,
                                         const Vec3& normal, double offset);

/// Number of pieces the surface falls into when cut along the given closed curves.
int pieces_after_cutting(const TriMesh& mesh, const std::vector<const SurfaceCurve*>& curves);

}  // namespace ropenet
