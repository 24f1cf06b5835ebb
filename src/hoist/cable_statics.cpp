// Cable statics as a QP: minimise ½ Σ c_m t_m² + ½ ε Σ_g λ_g² over t ≥ 0 (members) and λ ≥ 0
// (contact generators) subject to Σ_m t_m u_m + Σ_g λ_g g + load = 0 at every free node.
//
// ε: among contact forces that balance equally, the least. Without it a node the object presses
// from two sides (a rope over a thin plate, a knot in a crease) can be squeezed by any force at
// no cost: the optimum is unbounded along those forces, the interior point's iterates run off
// along them, and its verdict turns on rounding (measured on a rope over a thin plate: QPs that
// ended on the iteration limit are solved with ε in ~31 iterations, to residuals of 1e-13). ε is
// 1e-6 of the mean rope compliance (forces in units of the largest load): it moves the tensions
// by about a millionth, and cannot change whether a balance exists.
#include "ropenet/hoist/cable_statics.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "backends/qp/qp.h"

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

std::vector<Vec3> extreme_rays(const std::vector<Vec3>& rays) {
  if (rays.size() <= 3) return rays;
  Vec3 axis = Vec3::Zero();
  for (const Vec3& r : rays) axis += r.normalized();
  if (axis.norm() < 1e-9) return rays;
  axis.normalize();
  // Within ~87° of the mean: the cone is pointed and its central projection is bounded.
  constexpr double kPointed = 0.05;
  for (const Vec3& r : rays)
    if (r.normalized().dot(axis) < kPointed) return rays;
  const Vec3 e1 = (std::abs(axis.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(axis).normalized();
  const Vec3 e2 = axis.cross(e1);
  // Each ray where it meets the plane one unit along the axis: the cone's extreme rays are the
  // corners of these points' convex hull (Andrew's monotone chain; points on a hull side are
  // combinations of its corners and dropped).
  std::vector<std::array<double, 2>> at;
  for (const Vec3& r : rays) at.push_back({r.dot(e1) / r.dot(axis), r.dot(e2) / r.dot(axis)});
  std::vector<int> order(rays.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return at[a] < at[b]; });
  auto turn = [&](int o, int a, int b) {
    return (at[a][0] - at[o][0]) * (at[b][1] - at[o][1]) - (at[a][1] - at[o][1]) * (at[b][0] - at[o][0]);
  };
  constexpr double kCollinear = 1e-12;
  std::vector<int> hull;
  for (int pass = 0; pass < 2; ++pass) {  // lower hull left to right, then upper right to left
    const size_t start = hull.size();
    for (size_t k = 0; k < order.size(); ++k) {
      const int i = pass == 0 ? order[k] : order[order.size() - 1 - k];
      while (hull.size() >= start + 2 && turn(hull[hull.size() - 2], hull.back(), i) <= kCollinear) hull.pop_back();
      hull.push_back(i);
    }
    hull.pop_back();  // the last point starts the other chain
  }
  std::sort(hull.begin(), hull.end());
  hull.erase(std::unique(hull.begin(), hull.end()), hull.end());
  std::vector<Vec3> out;
  for (int i : hull) out.push_back(rays[i]);
  return out;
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

// A balance that nothing acts in (a net lying in a plane, balanced across it by nothing, with
// no load across it) asks 0 = 0; left in, the solver's row scaling would blow the round-off
// in such a row up into a constraint. Such rows are dropped.
SparseQp without_empty_rows(const SparseQp& qp) {
  constexpr double kEmpty = 1e-12;
  std::vector<double> largest(qp.A.rows(), 0.0);
  for (int k = 0; k < qp.A.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(qp.A, k); it; ++it)
      largest[it.row()] = std::max(largest[it.row()], std::abs(it.value()));
  std::vector<int> kept(qp.A.rows(), -1);
  int rows = 0;
  for (int i = 0; i < qp.A.rows(); ++i)
    if (largest[i] > kEmpty || std::abs(qp.b[i]) > kEmpty) kept[i] = rows++;
  if (rows == qp.A.rows()) return qp;
  SparseQp out;
  out.q = qp.q;
  out.c = qp.c;
  out.b = Eigen::VectorXd::Zero(rows);
  for (int i = 0; i < qp.A.rows(); ++i)
    if (kept[i] >= 0) out.b[kept[i]] = qp.b[i];
  std::vector<Eigen::Triplet<double>> entries;
  for (int k = 0; k < qp.A.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(qp.A, k); it; ++it)
      if (kept[it.row()] >= 0) entries.emplace_back(kept[it.row()], it.col(), it.value());
  out.A.resize(rows, qp.A.cols());
  out.A.setFromTriplets(entries.begin(), entries.end());
  return out;
}

}  // namespace

// The statics' options are the QP's that a caller sets: same defaults.
static_assert(CableStaticsOptions{}.tolerance == QpOptions{}.tolerance &&
              CableStaticsOptions{}.expect_infeasible == QpOptions{}.expect_infeasible &&
              CableStaticsOptions{}.first_penalty == QpOptions{}.first_penalty);

CableSolution solve_cable_statics(const CableNetwork& net, const CableStaticsOptions& options) {
  int rows = 0;
  const std::vector<int> row = node_rows(net, rows);
  const int members = static_cast<int>(net.members.size());
  int columns = members;
  // A rope point's stretch bears on several faces, each with its friction pyramid: most of
  // their generators lie inside the cone of the others. Only the cone's edges are columns
  // (the same balances, about half the unknowns).
  std::vector<std::vector<Vec3>> reactions(net.nodes.size());
  for (size_t i = 0; i < net.nodes.size(); ++i)
    if (!net.nodes[i].fixed) {
      reactions[i] = extreme_rays(net.nodes[i].reactions);
      columns += static_cast<int>(reactions[i].size());
    }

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
    for (const Vec3& g : reactions[i]) {
      qp.q[column] = kContactRegularisation;
      add_column_block(entries, row[i], column++, g);
    }
    qp.b.segment<3>(row[i]) = -net.nodes[i].load / scale;
  }
  qp.A.resize(rows, columns);
  qp.A.setFromTriplets(entries.begin(), entries.end());

  QpOptions qp_options;
  qp_options.tolerance = options.tolerance;
  qp_options.expect_infeasible = options.expect_infeasible;
  qp_options.first_penalty = options.first_penalty;
  const QpResult r = solve_qp(without_empty_rows(qp), qp_options);
  CableSolution s;
  s.iterations = r.iterations;
  s.penalty = r.penalty;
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
  s.feasible = r.status == QpStatus::kOptimal && s.max_residual <= std::max(1e-6, 1e3 * options.tolerance) * scale;
  return s;
}

namespace {

// Members chained through pass-through nodes: for each member, the first member of its chain.
struct Chains {
  std::vector<int> head;
  std::vector<char> pass_through;
};

int find_head(std::vector<int>& head, int m) {
  while (head[m] != m) m = head[m] = head[head[m]];
  return m;
}

Chains chain_members(const CableNetwork& net) {
  const size_t n = net.nodes.size();
  std::vector<std::vector<int>> at(n);
  for (size_t m = 0; m < net.members.size(); ++m) {
    at[net.members[m].a].push_back(static_cast<int>(m));
    at[net.members[m].b].push_back(static_cast<int>(m));
  }
  Chains c{std::vector<int>(net.members.size()), std::vector<char>(n, 0)};
  for (size_t m = 0; m < c.head.size(); ++m) c.head[m] = static_cast<int>(m);
  for (size_t i = 0; i < n; ++i) {
    const CableNode& node = net.nodes[i];
    if (node.fixed || !node.reactions.empty() || node.load.norm() > 0 || at[i].size() != 2 || at[i][0] == at[i][1]) continue;
    const int a = find_head(c.head, at[i][0]), b = find_head(c.head, at[i][1]);
    if (a == b) continue;  // a closed loop in the air: leave its last node be
    c.head[std::max(a, b)] = std::min(a, b);
    c.pass_through[i] = 1;
  }
  return c;
}

}  // namespace

CableSolution solve_cable_statics_of_form(const CableNetwork& net, const CableStaticsOptions& options) {
  Chains c = chain_members(net);
  // The merged network: the nodes that are not passed through, one member per chain, running
  // from the chain's end at one kept node to its end at the other.
  CableNetwork merged;
  std::vector<int> node_index(net.nodes.size(), -1);
  for (size_t i = 0; i < net.nodes.size(); ++i)
    if (!c.pass_through[i]) {
      node_index[i] = static_cast<int>(merged.nodes.size());
      merged.nodes.push_back(net.nodes[i]);
    }
  std::vector<int> chain_of(net.members.size(), -1), chain_member;
  for (size_t m = 0; m < net.members.size(); ++m) {
    const int h = find_head(c.head, static_cast<int>(m));
    if (chain_of[h] < 0) {
      chain_of[h] = static_cast<int>(merged.members.size());
      merged.members.push_back(CableMember{-1, -1, Vec3::Zero(), Vec3::Zero(), 0});
    }
    chain_of[m] = chain_of[h];
    CableMember& chain = merged.members[chain_of[m]];
    const CableMember& mem = net.members[m];
    chain.compliance += mem.compliance;
    for (int end = 0; end < 2; ++end) {
      const int node = end == 0 ? mem.a : mem.b;
      if (c.pass_through[node]) continue;
      const Vec3& direction = end == 0 ? mem.direction_at_a : mem.direction_at_b;
      if (chain.a < 0) {
        chain.a = node_index[node];
        chain.direction_at_a = direction;
      } else {
        chain.b = node_index[node];
        chain.direction_at_b = direction;
      }
    }
  }
  CableSolution s = solve_cable_statics(merged, options);
  std::vector<double> per_chain = std::move(s.tension);
  s.tension.assign(net.members.size(), 0.0);
  for (size_t m = 0; m < net.members.size(); ++m) s.tension[m] = per_chain[chain_of[m]];
  if (s.worst_node >= 0)
    for (size_t i = 0; i < node_index.size(); ++i)
      if (node_index[i] == s.worst_node) {
        s.worst_node = static_cast<int>(i);
        break;
      }
  return s;
}

}  // namespace ropenet
