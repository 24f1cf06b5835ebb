// The intake stage (DESIGN §3): repair, remesh to the target resolution, normalise, mass.
#include "ropenet/intake/intake.h"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "backends/cgal/cgal_backend.h"
#include "ropenet/core/errors.h"

namespace ropenet {
namespace {

// Edge length of an equilateral tessellation of `area` with `faces` triangles.
double edge_for_face_count(double area, int faces) {
  return std::sqrt(4.0 * area / (std::sqrt(3.0) * faces));
}

bool is_clean_closed_surface(const TriMesh& mesh) {
  try {
    if (!MeshAdjacency(mesh).closed()) return false;
  } catch (const std::invalid_argument&) {
    return false;
  }
  return !cgal::does_self_intersect(mesh);
}

// Isotropic remeshing to about `target` faces. CGAL's output has edges shorter than the length
// asked for, by a factor that depends on the input's own edges (hardly any splits or collapses
// happen when they are already close to the target). So the length is searched for: F ∝ 1/L²
// to start, then log-linear interpolation between the closest samples on either side of the
// target. The pass closest to the target is kept.
TriMesh remesh_to_face_count(const TriMesh& mesh, int target, int iterations,
                             double sharp_angle_deg, double& edge) {
  cgal::RemeshOptions ro;
  ro.iterations = iterations;
  ro.sharp_angle_deg = sharp_angle_deg;
  double length = 1.1 * edge_for_face_count(surface_area(mesh), target);
  TriMesh best;
  double best_error = INFINITY;
  double below_l = 0, below_f = 0, above_l = 0, above_f = 0;  // samples with F < / > target
  for (int pass = 0; pass < 6; ++pass) {
    ro.target_edge_length = length;
    TriMesh out = cgal::isotropic_remesh(mesh, ro);
    const double faces = out.num_faces();
    const double error = std::abs(faces / target - 1.0);
    if (error < best_error) {
      best_error = error;
      best = std::move(out);
      edge = length;
    }
    if (best_error <= 0.03) break;
    if (faces < target) below_l = length, below_f = faces;
    else above_l = length, above_f = faces;
    if (below_l > 0 && above_l > 0) {
      const double t = std::log(target / above_f) / std::log(below_f / above_f);
      length = std::exp(std::log(above_l) + t * (std::log(below_l) - std::log(above_l)));
    } else {
      length *= std::sqrt(faces / target);
    }
  }
  return best;
}

// Remeshing may fold thin creased parts into themselves. Keeping more creases as constraints
// usually avoids that; failing that, the unremeshed (valid) surface is kept.
TriMesh remesh_checked(const TriMesh& mesh, int target, int iterations, double& edge,
                       std::vector<std::string>& notes) {
  for (double sharp : {60.0, 30.0}) {
    TriMesh out = remesh_to_face_count(mesh, target, iterations, sharp, edge);
    if (is_clean_closed_surface(out)) {
      if (sharp != 60.0)
        notes.push_back("remeshed with creases over " + std::to_string(int(sharp)) +
                        "° kept (60° folded the surface)");
      return out;
    }
  }
  notes.push_back("remeshing folded the surface into itself; kept the unremeshed surface");
  edge = mean_edge_length(mesh);
  return mesh;
}

double extent_along(const TriMesh& mesh, const Vec3& axis) {
  double lo = INFINITY, hi = -INFINITY;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const double h = mesh.vertex(v).dot(axis);
    lo = std::min(lo, h);
    hi = std::max(hi, h);
  }
  return hi - lo;
}

// Largest extent across `up`, over horizontal directions 15° apart (the width a rigger would
// measure, nearly whatever the object's turn about up).
double width_across(const TriMesh& mesh, const Vec3& up) {
  const Vec3 a = up.unitOrthogonal(), b = up.cross(a);
  double widest = 0;
  for (int k = 0; k < 12; ++k) {
    const double phi = M_PI * k / 12;
    widest = std::max(widest, extent_along(mesh, std::cos(phi) * a + std::sin(phi) * b));
  }
  return widest;
}

std::string figure(double x, int digits) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(digits) << x;
  return o.str();
}

// Where no mass is given, the object's size and mass are assumed (--height-m or 1 m, times the
// density): a flat mesh read with the wrong up axis, or an assumed mass past what this kind of
// lift is for, stops here with what to give instead (issue [3/5], "plausible inputs").
void check_assumed_size(const std::string& source, const TriMesh& model, const IntakeOptions& o, double extent_up,
                        double height_m, double mass_kg) {
  const double width = width_across(model, o.up);
  const std::string give = "; give the right --up, the object's --height-m, or its --mass-kg";
  if (extent_up < kFlatAspect * width)
    throw InputError(source, 0,
                     "the object is " + figure(width / std::max(extent_up, 1e-300), 0) +
                         " times as wide as it is tall along the up axis (" + figure(o.up.x(), 2) + "," +
                         figure(o.up.y(), 2) + "," + figure(o.up.z(), 2) + "): a flat mesh, or the wrong up axis" + give);
  if (mass_kg > kMaxAssumedMassKg)
    throw InputError(source, 0,
                     "the assumed mass is " + figure(mass_kg / 1000, 1) + " t (" + figure(o.density_kg_m3, 0) +
                         " kg/m3 at a height of " + figure(height_m, 2) + " m), over " +
                         figure(kMaxAssumedMassKg / 1000, 0) + " t" + give);
}

void check_options(const IntakeOptions& o) {
  if (o.target_faces < 200 || o.target_faces > 5000000)
    throw UsageError("--target-faces must be between 200 and 5000000");
  if (o.height_m && !(*o.height_m > 0 && std::isfinite(*o.height_m)))
    throw UsageError("--height-m must be a positive number");
  if (o.unit_m && !(*o.unit_m > 0 && std::isfinite(*o.unit_m)))
    throw UsageError("--unit-m must be a positive number");
  if (o.height_m && o.unit_m) throw UsageError("give --height-m or --unit-m, not both");
  if (o.mass_kg && !(*o.mass_kg > 0 && std::isfinite(*o.mass_kg)))
    throw UsageError("--mass-kg must be a positive number");
  if (!(o.density_kg_m3 > 0 && std::isfinite(o.density_kg_m3)))
    throw UsageError("--density must be a positive number");
  if (o.repair.forced_alpha_unit &&
      !(*o.repair.forced_alpha_unit > 0 && *o.repair.forced_alpha_unit < 1))
    throw UsageError("--envelope must be in (0, 1) (a length in the unit frame)");
  if (std::abs(o.up.norm() - 1.0) > 1e-9) throw UsageError("--up must be a unit vector");
}

}  // namespace

Vec3 parse_up(const std::string& text) {
  std::string t = text;
  double sign = 1;
  if (!t.empty() && (t[0] == '-' || t[0] == '+') && t.size() == 2) {
    sign = t[0] == '-' ? -1 : 1;
    t = t.substr(1);
  }
  if (t == "x" || t == "X") return Vec3(sign, 0, 0);
  if (t == "y" || t == "Y") return Vec3(0, sign, 0);
  if (t == "z" || t == "Z") return Vec3(0, 0, sign);
  std::stringstream ss(text);
  Vec3 v;
  char c1 = 0, c2 = 0;
  if ((ss >> v.x() >> c1 >> v.y() >> c2 >> v.z()) && c1 == ',' && c2 == ',' && v.norm() > 0 &&
      v.allFinite()) {
    std::string rest;
    if (!(ss >> rest)) return v.normalized();
  }
  throw UsageError("--up must be x, y, z, -x, -y, -z or three numbers a,b,c (got '" + text + "')");
}

IntakeResult compute_intake(const RawMesh& raw, const IntakeOptions& options, Progress* progress) {
  check_options(options);
  IntakeResult r;
  r.up = options.up;
  r.input_vertices = static_cast<int>(raw.points.size());
  r.input_faces = static_cast<int>(raw.polygons.size());

  RepairResult repaired = repair_surface(raw, options.repair);
  Box3 input_box;
  for (const Vec3& p : repaired.soup.points) input_box.extend(p);
  r.frame = frame_of_box(input_box);
  r.repair = repaired.repair;
  r.repair_reasons = repaired.reasons;
  r.envelope_alpha_unit = r.frame.length_to_unit(repaired.alpha);
  r.envelope_offset_unit = r.frame.length_to_unit(repaired.offset);
  if (progress && r.repair != "none") {
    std::string why;
    for (const auto& s : repaired.reasons) why += (why.empty() ? "" : "; ") + s;
    progress->note("input " + r.repair + ": " + why);
  }
  if (progress) progress->fraction(0.4);

  const TriMesh unit = to_unit_frame(repaired.mesh, r.frame);
  r.surface = remesh_checked(unit, options.target_faces, options.remesh_iterations,
                             r.target_edge_unit, r.notes);
  if (progress) progress->fraction(0.9);

  const double extent_model = extent_along(repaired.mesh, options.up);
  if (options.unit_m) {
    r.meters_per_unit = *options.unit_m;
  } else if (!options.height_m && raw.format == "shape") {
    r.meters_per_unit = 1;  // the built-in objects are modelled in metres (`ropenet shapes`)
  } else {
    const double height = options.height_m.value_or(1.0);
    if (!(extent_model > 0))
      throw InputError(raw.source, 0, "the object has no extent along the up axis");
    r.meters_per_unit = height / extent_model;
  }
  const MassProperties mp = mass_properties(r.surface);
  const double meters_per_unit_frame = r.meters_per_unit / r.frame.scale;
  r.volume_m3 = mp.volume * std::pow(meters_per_unit_frame, 3);
  r.center_of_gravity = mp.centroid;
  r.mass_kg = options.mass_kg.value_or(options.density_kg_m3 * r.volume_m3);
  r.mass_assumed = !options.mass_kg;
  if (r.mass_assumed)
    check_assumed_size(raw.source, repaired.mesh, options, extent_model, extent_model * r.meters_per_unit, r.mass_kg);
  for (const auto& n : r.notes)
    if (progress) progress->note(n);
  return r;
}

}  // namespace ropenet
