// A smooth 4-RoSy cross field on the faces, aligned with the key loops (paper §4.2): at a key
// loop one cross direction is the loop's tangent, so the perpendicular, along which assistant
// curves leave the loop, is a field direction too. Power field (Knöppel et al. 2013): per face
// z = e^{4iθ} in a local frame; minimise Σ_edges w_e |z_f − ρ_fg z_g|² (ρ: parallel transport
// across the edge) + Σ_f α_f |z_f − t_f|² with the faces a loop crosses fixed to the loop's
// tangent and a soft pull towards the nearest loop's direction that fades with geodesic
// distance, exp(−d²/2σ²) — the paper's weight on Instant Meshes' smoothing. One sparse solve.
#pragma once

#include <array>
#include <vector>

#include "ropenet/core/mesh.h"
#include "ropenet/loops/key_loops.h"

namespace ropenet {

struct CrossFieldOptions {
  double falloff = 0.1;    ///< σ of exp(−d²/2σ²), unit frame: how far a loop's pull reaches
  double alignment = 0.1;  ///< weight of that pull relative to smoothness
  bool edge_weights = true;  ///< smoothness weighted by the paper's exp(−d²/2) (unit frame)
  int smoothing_sweeps = 50; ///< nonlinear sweeps of the unit field after the linear solve
};

struct Singularity {
  int vertex = -1;
  Vec3 position = Vec3::Zero();
  double index = 0;  ///< multiple of 1/4: +1/4 (three-valent cross), −1/4 (five-valent), …
};

struct CrossField {
  std::vector<Vec3> direction;   ///< per face: one unit field direction in the face's plane
  std::vector<Vec3> normal;      ///< per face: unit normal (the 4 directions are ±d, ±n×d)
  std::vector<char> constrained; ///< per face: fixed by a key loop
  std::vector<double> distance;  ///< per face: geodesic distance to the nearest key loop
  std::vector<Singularity> singularities;
  double energy = 0;             ///< smoothness energy Σ w_e |z_f − ρ z_g|² / Σ w_e, in [0, 4]

  /// The field direction in face f closest to `heading` (which need not be unit length).
  Vec3 closest_direction(int f, const Vec3& heading) const;
};

CrossField compute_cross_field(const TriMesh& mesh, const std::vector<KeyLoop>& loops,
                               const CrossFieldOptions& options = {});

/// Smoothness energy of an arbitrary per-face direction field (for comparison, e.g. with a
/// random field): Σ_edges |z_f − ρ_fg z_g|² / #edges with |z| = 1.
double cross_field_energy(const TriMesh& mesh, const std::vector<Vec3>& direction);

/// Index of the field at every vertex (sums to the Euler characteristic on a closed surface).
std::vector<double> vertex_indices(const TriMesh& mesh, const std::vector<Vec3>& direction);

}  // namespace ropenet
