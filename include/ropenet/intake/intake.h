// The intake stage: read → check/repair → isotropic remesh → unit frame, physical units, mass.
// DESIGN §3 "Intake". Later stages see an even tessellation whatever the input's.
#pragma once

#include <string>
#include <vector>

#include "ropenet/core/frame.h"
#include "ropenet/core/mesh.h"
#include "ropenet/core/progress.h"
#include "ropenet/intake/read_mesh.h"
#include "ropenet/intake/repair.h"

namespace ropenet {

struct IntakeOptions {
  RepairOptions repair;              ///< alpha wrap parameters
  int target_faces = 20000;          ///< isotropic remeshing target (faces)
  int remesh_iterations = 5;         ///< CGAL isotropic_remeshing iterations
  Vec3 up = Vec3(0, 0, 1);           ///< vertical axis, model frame, unit length
  std::optional<double> height_m;    ///< physical extent along `up` (default 1 m)
  std::optional<double> unit_m;      ///< metres per model unit (instead of height_m)
  std::optional<double> mass_kg;     ///< object mass (instead of density × volume)
  double density_kg_m3 = 2000.0;     ///< used when mass_kg is not given
};

struct IntakeResult {
  TriMesh surface;                   ///< closed, outward, remeshed surface, unit frame
  Frame frame;                       ///< unit = (model − center) · scale
  Vec3 up = Vec3(0, 0, 1);           ///< vertical axis (unit vector; frames share axes)
  int input_vertices = 0;            ///< as read from the file
  int input_faces = 0;               ///< polygons as read from the file
  std::string repair = "none";       ///< "none", "reoriented" or "wrapped"
  std::vector<std::string> repair_reasons;
  double envelope_alpha_unit = 0;    ///< wrap parameters, unit frame (0 if not wrapped)
  double envelope_offset_unit = 0;
  double target_edge_unit = 0;       ///< remeshing edge length, unit frame
  double meters_per_unit = 1;        ///< metres per MODEL unit
  double volume_m3 = 0;              ///< of the solid bounded by `surface`
  double mass_kg = 0;
  bool mass_assumed = false;         ///< from the density, not given (--mass-kg)
  Vec3 center_of_gravity = Vec3::Zero();  ///< unit frame (volume centroid, uniform density)
  std::vector<std::string> notes;    ///< decisions worth a log line
};

/// Where the mass is assumed (no --mass-kg, the size from --height-m or 1 m): an object whose
/// extent along up is under this share of its width is taken for a flat mesh, or one read with
/// the wrong up axis, and refused (exit 3) ...
constexpr double kFlatAspect = 1.0 / 20;
/// ... and so is an assumed mass over this: past what a rope-net lift is for, and most often a
/// wrong size or up axis (a plate read on edge at 1 m height).
constexpr double kMaxAssumedMassKg = 10000;

/// Parses --up: "x", "y", "z", "-x", "+y", ... or "a,b,c". Throws UsageError.
Vec3 parse_up(const std::string& text);

/// Runs the whole intake on a read soup.
IntakeResult compute_intake(const RawMesh& raw, const IntakeOptions& options = {},
                            Progress* progress = nullptr);

}  // namespace ropenet
