// Shortest rope between fixed ends: projected Newton steps on the Dirichlet energy.
#include "ropenet/core/shortest_rope.h"

#include <algorithm>
#include <cmath>

#include "ropenet/core/knot_geometry.h"

namespace ropenet {
namespace {

// A point's contact with the offset surface: whether it is held there, and the outward normal.
struct Contact {
  bool active = false;
  Vec3 normal = Vec3::UnitZ();
};

double dirichlet_energy(const Polyline& line) {
  double e = 0;
  for (size_t i = 1; i < line.size(); ++i) e += (line[i] - line[i - 1]).squaredNorm();
  return e;
}

// Solves −δ_{i−1} + D_i δ_i − δ_{i+1} = b_i (i = 0..m−1, δ outside that range zero) by block
// Thomas elimination; D_i is symmetric positive definite and ≥ 2I, so it is stable.
std::vector<Vec3> solve_block_tridiagonal(const std::vector<Eigen::Matrix3d>& diag, const std::vector<Vec3>& rhs) {
  const size_t m = diag.size();
  std::vector<Eigen::Matrix3d> upper(m);  // c'_i
  std::vector<Vec3> y(m);                 // b'_i
  for (size_t i = 0; i < m; ++i) {
    const Eigen::Matrix3d pivot = i == 0 ? diag[0] : Eigen::Matrix3d(diag[i] + upper[i - 1]);
    const Eigen::Matrix3d inverse = pivot.inverse();
    upper[i] = -inverse;
    y[i] = inverse * (i == 0 ? rhs[0] : Vec3(rhs[i] + y[i - 1]));
  }
  std::vector<Vec3> x(m);
  for (size_t k = m; k-- > 0;) x[k] = k + 1 == m ? y[k] : Vec3(y[k] - upper[k] * x[k + 1]);
  return x;
}

}  // namespace

Vec3 offset_normal(const SurfaceDistance::Query& q, const Vec3& p) {
  const Vec3 d = p - q.closest;
  // Outside, the direction from the nearest point is the offset surface's exact normal (it is
  // rounded about edges and corners); on or inside the surface only the pseudo-normal is.
  return q.signed_distance > 1e-9 && d.norm() > 0 ? Vec3(d.normalized()) : q.normal;
}

Vec3 onto_offset(const SurfaceDistance& distance, const Vec3& p, double clearance) {
  const SurfaceDistance::Query q = distance.query(p);
  const Vec3 on = q.closest + clearance * offset_normal(q, p);
  // In a concave corner one projection may land short of the clearance; push_out repeats.
  return distance.push_out(on, clearance);
}

bool segment_crosses_object(const SurfaceDistance& distance, const Vec3& a, const Vec3& b) {
  // The segment's own boxes only: cheaper than the two nearest-point queries that would show
  // its ends too far from the surface for it to reach (a point in the air opens many boxes).
  return distance.tree().segment_meets_surface(a, b);
}

namespace {

// Appends to `out` (which ends where the chord starts) the chord to b, bent round the edges and
// corners of the object it cuts: its middle pushed out to the clearance, a few levels deep.
// False where the chord passes through the object instead: no bending on one side mends it (a
// half stays through at every level), the way out from its middle is long beside the chord (a
// body, not an edge), or it enters and leaves by faces looking nearly opposite ways (across a
// plate or a rod; a sharp rim of 60° still bends round).
bool append_bent_round(const SurfaceDistance& distance, Polyline& out, const Vec3& b, double clearance, int levels) {
  const Vec3 a = out.back();
  if (!segment_crosses_object(distance, a, b)) {
    out.push_back(b);
    return true;
  }
  const auto enter = distance.tree().first_intersection(a, b), leave = distance.tree().first_intersection(b, a);
  if (levels == 0 || !enter || !leave) return false;
  const TriMesh& mesh = distance.tree().mesh();
  if (face_normal(mesh, enter->face).dot(face_normal(mesh, leave->face)) < -0.9) return false;
  // Only a clip: the way out from the chord's middle is short beside the chord (not a way
  // round a body the chord runs through).
  const Vec3 middle = distance.push_out(0.5 * (a + b), clearance);
  if ((middle - 0.5 * (a + b)).norm() > 0.5 * (b - a).norm()) return false;
  return append_bent_round(distance, out, middle, clearance, levels - 1) &&
         append_bent_round(distance, out, b, clearance, levels - 1);
}

constexpr int kBendLevels = 4;

}  // namespace

bool segment_passes_through(const SurfaceDistance& distance, const Vec3& a, const Vec3& b, double clearance) {
  Polyline out = {a};
  return !append_bent_round(distance, out, b, clearance, kBendLevels);
}

Polyline bent_round_corners(const SurfaceDistance& distance, const Polyline& line, double clearance) {
  Polyline out = {line.front()};
  for (size_t i = 1; i < line.size(); ++i) {
    const size_t before = out.size();
    if (!append_bent_round(distance, out, line[i], clearance, kBendLevels)) {
      out.resize(before);
      out.push_back(line[i]);
    }
  }
  return out;
}

Polyline resample_rope(const SurfaceDistance& distance, const Polyline& line, double spacing, double clearance) {
  const double length = polyline_length(line);
  const int pieces = std::max(2, static_cast<int>(std::ceil(length / spacing)));
  Polyline out = {line.front()};
  for (int i = 1; i < pieces; ++i)
    out.push_back(distance.push_out(point_at_arc_length(line, length * i / pieces), clearance));
  out.push_back(line.back());
  // A chord between two points outside may still cut an edge or corner of the object.
  return bent_round_corners(distance, out, clearance);
}

double bend_in_air(const SurfaceDistance& distance, double contact, const Polyline& line, size_t i) {
  const Vec3 a = line[i] - line[i - 1], b = line[i + 1] - line[i];
  if (a.norm() == 0 || b.norm() == 0 || distance.query(line[i]).signed_distance <= contact) return 0;
  return 1 - a.normalized().dot(b.normalized());
}

namespace {

// Whether segment [a, b] keeps half the clearance from the object all along: the shortener's
// own chords between points on a curved stretch of the offset surface dip into it too (by s²κ/8
// at spacing s; beside a tight rim they were seen to fold to 0.70 of it), and the centre line must stay
// outside (validate's penetration).
bool keeps_clearance(const SurfaceDistance& distance, const Vec3& a, const Vec3& b, double clearance) {
  if (segment_crosses_object(distance, a, b)) return false;
  const double floor = 0.5 * clearance;
  const int samples = std::max(2, static_cast<int>(std::ceil((b - a).norm() / (0.25 * clearance))));
  for (int s = 0; s <= samples; ++s)
    if (distance.query(a + (b - a) * (static_cast<double>(s) / samples)).signed_distance < floor) return false;
  return true;
}

// Point i moved where it is straight between its neighbours, or onto the surface; false if
// neither keeps the clearance (or its neighbours coincide: no chord).
bool straighten_point(const SurfaceDistance& distance, Polyline& line, size_t i, double clearance) {
  const Vec3 &a = line[i - 1], &b = line[i + 1];
  const Vec3 chord = b - a;
  if (chord.squaredNorm() == 0) return false;
  const double t = std::clamp((line[i] - a).dot(chord) / chord.squaredNorm(), 0.0, 1.0);
  for (const Vec3& q : {Vec3(a + t * chord), onto_offset(distance, line[i], clearance)})
    if (keeps_clearance(distance, a, q, clearance) && keeps_clearance(distance, q, b, clearance)) {
      line[i] = q;
      return true;
    }
  return false;
}

}  // namespace

int straighten_in_air(const SurfaceDistance& distance, Polyline& line, double clearance, double contact, double tol) {
  int moved = 0;
  // A moved point may bend its neighbours in turn; a few sweeps settle it (each point's move
  // only straightens, so the rope never lengthens).
  for (int sweep = 0; sweep < 20; ++sweep) {
    bool changed = false;
    for (size_t i = 1; i + 1 < line.size(); ++i)
      if (bend_in_air(distance, contact, line, i) > tol && straighten_point(distance, line, i, clearance)) {
        ++moved;
        changed = true;
      }
    if (!changed) break;
  }
  return moved;
}

bool exchange_up_to_meeting(const SurfaceDistance* distance, Polyline& a, Polyline& b, double skip, double touch) {
  double sa = 0;
  for (size_t i = 1; i + 1 < a.size(); ++i) {
    sa += (a[i] - a[i - 1]).norm();
    if (sa < skip) continue;
    double sb = 0;
    for (size_t j = 1; j + 1 < b.size(); ++j) {
      sb += (b[j] - b[j - 1]).norm();
      if (sb < skip || (a[i] - b[j]).norm() > touch) continue;
      if (distance && segment_crosses_object(*distance, a[i], b[j])) continue;
      Polyline na(b.begin(), b.begin() + j + 1), nb(a.begin(), a.begin() + i + 1);
      na.insert(na.end(), a.begin() + i, a.end());
      nb.insert(nb.end(), b.begin() + j, b.end());
      a.swap(na);
      b.swap(nb);
      return true;
    }
  }
  return false;
}

// A press on the surface below this (of the spacing, in the Dirichlet pull's units) is rounding.
constexpr double kLeastPress = 1e-9;

ShortenReport shorten_between_fixed_ends(const SurfaceDistance& distance, Polyline& line, const ShortenOptions& opt) {
  ShortenReport report;
  line = resample_rope(distance, line, opt.spacing, opt.clearance);
  const int m = static_cast<int>(line.size()) - 2;  // interior points
  if (m <= 0) {
    report.converged = true;
    line = bent_round_corners(distance, line, opt.clearance);
    return report;
  }
  // A contact point's normal motion is held by this stiffness (relative to the rope's 2).
  constexpr double kContactStiffness = 1e4;
  const double band = 0.1 * opt.clearance + 1e-9;
  std::vector<Eigen::Matrix3d> diag(m);
  std::vector<Vec3> rhs(m);
  std::vector<Contact> contact(m);
  // Each point's signed distance is at least this: its last query's less how far it has moved
  // since (the distance is 1-Lipschitz, and a point that stays farther out than it moves cannot
  // have crossed the surface). A point in the air this far out needs no query to be known out
  // of contact and clear, and queries there are the dear ones (many boxes are near enough).
  std::vector<double> clear_at_least(m, -INFINITY), trial_clear(m);
  for (report.iterations = 0; report.iterations < opt.max_iterations; ++report.iterations) {
    for (int i = 0; i < m; ++i) {
      const Vec3& p = line[i + 1];
      const Vec3 laplacian = line[i] + line[i + 2] - 2 * p;
      diag[i] = 2 * Eigen::Matrix3d::Identity();
      rhs[i] = laplacian;
      contact[i].active = false;
      if (clear_at_least[i] > opt.clearance + band) continue;
      const SurfaceDistance::Query q = distance.query(p);
      clear_at_least[i] = q.signed_distance;
      contact[i].normal = offset_normal(q, p);
      // In contact when on the offset surface and pulled into it (the surface can only push).
      contact[i].active = q.signed_distance <= opt.clearance + band && laplacian.dot(contact[i].normal) < 0;
      if (contact[i].active) {
        const Vec3& n = contact[i].normal;
        diag[i] += kContactStiffness * n * n.transpose();
        const double push = -laplacian.dot(n);
        Vec3 sideways = laplacian + push * n;
        // Friction takes up to μ·push of the sideways pull; a point it holds does not move. Only
        // a point that presses on the surface is held: on a flat face a straight rope's press is
        // rounding, and held there it could not follow its neighbours straight.
        const double excess = sideways.norm() - opt.friction * push;
        if (excess <= 0 && push > kLeastPress * opt.spacing) {
          diag[i] += kContactStiffness * (Eigen::Matrix3d::Identity() - n * n.transpose());
          sideways.setZero();
        } else {
          sideways *= excess / sideways.norm();
        }
        rhs[i] = sideways;
      }
    }
    const std::vector<Vec3> step = solve_block_tridiagonal(diag, rhs);
    double longest = 0;
    for (const Vec3& s : step) longest = std::max(longest, s.norm());
    if (longest < opt.move_tol) {
      report.converged = true;
      break;
    }
    // At most two spacings per step, so a step cannot jump over a thin part of the object.
    double scale = std::min(1.0, 2 * opt.spacing / longest);
    const double energy = dirichlet_energy(line);
    bool accepted = false, energy_stalled = false;
    Polyline trial = line;
    for (int attempt = 0; attempt < 8 && !accepted; ++attempt, scale *= 0.5) {
      for (int i = 0; i < m; ++i) {
        const Vec3 p = line[i + 1] + scale * step[i];
        const double out = clear_at_least[i] - scale * step[i].norm();
        trial_clear[i] = -INFINITY;  // pushed or projected: queried again
        if (contact[i].active) {
          trial[i + 1] = onto_offset(distance, p, opt.clearance);
        } else if (out >= opt.clearance * (1 - 1e-9)) {  // push_out would leave it where it is
          trial[i + 1] = p;
          trial_clear[i] = out;
        } else {
          trial[i + 1] = distance.push_out(p, opt.clearance);
        }
      }
      if (dirichlet_energy(trial) > energy * (1 + 1e-12)) {
        energy_stalled = true;
        continue;
      }
      energy_stalled = false;
      bool crosses = false;
      for (int i = 0; i + 1 < static_cast<int>(trial.size()) && !crosses; ++i)
        crosses = segment_passes_through(distance, trial[i], trial[i + 1], opt.clearance) ||
                  (i > 0 && segment_passes_through(distance, line[i], trial[i], opt.clearance));
      accepted = !crosses;
    }
    if (!accepted) {
      // No step size lowers the energy: a minimum to the model's accuracy. Otherwise every
      // size that lowered it would have crossed the object.
      report.converged = energy_stalled;
      report.blocked = !energy_stalled;
      break;
    }
    double moved = 0;
    for (int i = 1; i <= m; ++i) moved = std::max(moved, (trial[i] - line[i]).norm());
    line.swap(trial);
    clear_at_least = trial_clear;
    if (moved < opt.move_tol) {
      report.converged = true;
      break;
    }
  }
  // The steps let chords cut an edge by a little (points evenly spaced round a sharp edge
  // always do): the rope handed back goes round it.
  line = bent_round_corners(distance, line, opt.clearance);
  return report;
}

}  // namespace ropenet
