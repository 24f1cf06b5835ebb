// Cable statics as a QP: minimise ½ Σ c_m t_m² + ½ ε Σ_g λ_g² over t ≥ 0 (members) and λ ≥ 0
// (contact generators) subject to Σ_m t_m u_m + Σ_g λ_g g + load = 0 at every free node.
//
// ε: among contact forces that balance equally, the least. Without it a node the object presses
// from two sides (a rope over a thin plate, a knot in a crease) can be squeezed by any force at
// no cost: the optimum is unbounded along those forces, the interior point's iterates run off
// along them, and its verdict turns on rounding (5 of the hammer's 12 statics QPs ended on the
// iteration limit; with ε all 12 are solved in ~31 iterations, to residuals of 1e-13). ε is
// 1e-6 of the mean rope compliance (forces in units of the largest load): it moves the tensions
// by about a millionth, and cannot change whether a balance exists.
#include "ropenet/hoist/cable_statics.h"

#include <algorithm>
#include <cmath>

namespace ropenet {

std::vector<Vec3> friction_pyramid(const Vec3& normal, double mu, const Vec3& along) {
  const Vec3 n = normal.normalized();
  if (mu <= 0) return {n};
  Vec3 t1 = along - along.dot(n) * n;
  if (t1.norm() < 1e-9) t1 = (std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(n);
  t1.normalize();
  const Vec3 t2 = n.cross(t1);
  return {n + mu * t1, n - mu * t1, n + mu * t2, n - mu * t2};
}

namespace {

constexpr double kContactRegularisation = 1e-6;  // ε, of the mean compliance (see the top)

// Rows of the free nodes: 3 per node, in node order; -1 for fixed nodes.
std::vector<int> node_rows(const CableNetwork& net, int& rows) {
  std::vector<int> first(net.nodes.size(), -1);
  rows = 0;
  for (size_t i = 0; i < net.nodes.size(); ++i)
    if (!net.nodes[i].fixed) {
      first[i] = rows;
      rows += 3;
    }
  return first;
}

void add_column_block(std::vector<Eigen::Triplet<double>>& entries, int row, int column, const Vec3& v) {
  if (row < 0) return;
  for (int k = 0; k < 3; ++k)
    if (v[k] != 0) entries.emplace_back(row + k, column, v[k]);
}

}  // namespace

CableSolution solve_cable_statics(const CableNetwork& net, double tolerance) {
  int rows = 0;
  const std::vector<int> row = node_rows(net, rows);
  const int members = static_cast<int>(net.members.size());
  int columns = members;
  for (size_t i = 0; i < net.nodes.size(); ++i)
    if (!net.nodes[i].fixed) columns += static_cast<int>(net.nodes[i].reactions.size());

  // Loads are scaled to order one so the solver's tolerances mean the same on every object.
  double scale = 0;
  for (const CableNode& n : net.nodes) scale = std::max(scale, n.load.norm());
  if (scale <= 0) scale = 1;
  double mean_compliance = 0;
  for (const CableMember& m : net.members) mean_compliance += m.compliance / std::max(members, 1);
  if (mean_compliance <= 0) mean_compliance = 1;

  SparseQp qp;
  qp.q = Eigen::VectorXd::Zero(columns);
  qp.c = Eigen::VectorXd::Zero(columns);
  qp.b = Eigen::VectorXd::Zero(rows);
  std::vector<Eigen::Triplet<double>> entries;
  for (int m = 0; m < members; ++m) {
    const CableMember& mem = net.members[m];
    qp.q[m] = mem.compliance / mean_compliance;
    add_column_block(entries, row[mem.a], m, mem.direction_at_a);
    add_column_block(entries, row[mem.b], m, mem.direction_at_b);
  }
  int column = members;
  for (size_t i = 0; i < net.nodes.size(); ++i) {
    if (net.nodes[i].fixed) continue;
    for (const Vec3& g : net.nodes[i].reactions) {
      qp.q[column] = kContactRegularisation;
      add_column_block(entries, row[i], column++, g);
    }
    qp.b.segment<3>(row[i]) = -net.nodes[i].load / scale;
  }
  qp.A.resize(rows, columns);
  qp.A.setFromTriplets(entries.begin(), entries.end());

  QpOptions options;
  options.tolerance = tolerance;
  const QpResult r = solve_qp(qp, options);
  CableSolution s;
  s.status = r.status;
  s.iterations = r.iterations;
  s.tension.assign(members, 0.0);
  for (int m = 0; m < members; ++m) s.tension[m] = std::max(0.0, r.x[m]) * scale;
  // The residual is measured on the returned forces, not taken from the solver.
  const Eigen::VectorXd x = r.x.cwiseMax(0.0);
  const Eigen::VectorXd residual = qp.A * x - qp.b;
  for (size_t i = 0; i < net.nodes.size(); ++i) {
    if (row[i] < 0) continue;
    const double r = residual.segment<3>(row[i]).norm() * scale;
    if (r > s.max_residual) {
      s.max_residual = r;
      s.worst_node = static_cast<int>(i);
    }
  }
  for (int m = 0; m < members; ++m) s.energy += 0.5 * net.members[m].compliance * s.tension[m] * s.tension[m];
  s.feasible = r.status == QpStatus::kOptimal && s.max_residual <= std::max(1e-6, 1e3 * tolerance) * scale;
  return s;
}

}  // namespace ropenet
