// Form-finding of the part of a net a hoist lifts off the object: the least potential energy of
// an elastic, tension-only cable net,
//   Π(x) = Σ_m ψ_m(|x_b − x_a| − L_m) + Σ_i κ φ(c − d(x_i)) − Σ_i F_i·x_i,
// ψ_m the rope's spring (stiffness EA / L_m, nothing when slack), d the signed distance to the
// surface, c the rope's clearance, φ a one-sided contact spring far stiffer than the ropes. The
// rope terms are convex; damped Newton (Levenberg–Marquardt) with a line search finds the minimum.
//
// Contact is an active set over rounds. A node resting on the object stays where it is — its
// friction holds it; the QP afterwards checks that it can — until the ropes to lifted nodes and
// its load pull it off; then it moves freely. A lifted node that comes down on the object rests
// where it landed. Sliding is not followed (a node pulled along the surface beyond its friction
// stays, and the QP then says the pair slips): see docs/design-notes.md.
#include "hoist/detail/form_finding.h"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>

#include "tighten/shortest_rope.h"

namespace ropenet::detail {
namespace {

using SpMat = Eigen::SparseMatrix<double>;

constexpr int kNewtonSteps = 200;
// Newton may stall short of its tolerance; that close, the QP on the found geometry settles
// the last digits (or says the pair does not hold).
constexpr double kStalled = 100;
constexpr double kSoftStretch = 1e-6;  // unit frame: see soft_hinge
constexpr double kSoftContact = 1e-6;  // unit frame

enum class NodeState { kResting, kMoving, kFixed };

struct Problem {
  const CableNetwork& net;
  const std::vector<double>& rest;
  const SurfaceDistance& distance;
  double ea = 1, clearance = 0, contact_stiffness = 1;
  std::vector<NodeState> state;
  std::vector<int> row;  // node → its position's first unknown, or -1 when it stays put
  int rows = 0;          // 3 per moving node
};

// A one-sided spring of stiffness k at an extension s: nothing for s ≤ 0, cubic over the first
// `soft` (so a rope at its length, or a node touching the object without pressing, does not
// flip Newton's Hessian between nothing and k from one step to the next), quadratic beyond.
struct Hinge {
  double energy = 0, force = 0, stiffness = 0;
};
Hinge soft_hinge(double k, double soft, double s) {
  if (s <= 0) return {};
  if (s <= soft) return {k * s * s * s / (6 * soft), k * s * s / (2 * soft), k * s / soft};
  return {k * (0.5 * s * s - 0.5 * soft * s + soft * soft / 6), k * (s - 0.5 * soft), k};
}

// Member m's spring at the positions x; `unit` is the way it pulls node a (towards b).
Hinge member_spring(const Problem& p, int m, const std::vector<Vec3>& x, Vec3& unit, double& length) {
  const CableMember& mem = p.net.members[m];
  const Vec3 d = x[mem.b] - x[mem.a];
  length = d.norm();
  unit = length > 0 ? Vec3(d / length) : Vec3::Zero();
  return soft_hinge(p.ea / p.rest[m], kSoftStretch, length - p.rest[m]);
}

// The contact spring of a node at x; `normal` is the way out of the object.
Hinge contact_spring(const Problem& p, const Vec3& x, Vec3& normal) {
  const SurfaceDistance::Query q = p.distance.query(x);
  normal = offset_normal(q, x);
  return soft_hinge(p.contact_stiffness, kSoftContact, p.clearance - q.signed_distance);
}

double energy(const Problem& p, const std::vector<Vec3>& x) {
  double e = 0;
  for (size_t m = 0; m < p.net.members.size(); ++m) {
    Vec3 u;
    double length;
    e += member_spring(p, static_cast<int>(m), x, u, length).energy;
  }
  for (size_t i = 0; i < x.size(); ++i) {
    if (p.row[i] < 0) continue;
    Vec3 n;
    e += contact_spring(p, x[i], n).energy - p.net.nodes[i].load.dot(x[i]);
  }
  return e;
}

// The force of node i's ropes and load on it (not the object's).
Vec3 rope_force_on(const Problem& p, int i, const std::vector<Vec3>& x, const std::vector<std::vector<int>>& members_at) {
  Vec3 f = p.net.nodes[i].load;
  for (int m : members_at[i]) {
    Vec3 u;
    double length;
    const double t = member_spring(p, m, x, u, length).force;
    f += p.net.members[m].a == i ? Vec3(t * u) : Vec3(-t * u);
  }
  return f;
}

// ∇Π and its Hessian over the moving nodes' positions.
void gradient_and_hessian(const Problem& p, const std::vector<Vec3>& x, Eigen::VectorXd& g, SpMat& h) {
  g = Eigen::VectorXd::Zero(p.rows);
  std::vector<Eigen::Triplet<double>> entries;
  auto add_block = [&](int r, int c, const Eigen::Matrix3d& k) {
    if (r < 0 || c < 0) return;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        if (k(i, j) != 0) entries.emplace_back(r + i, c + j, k(i, j));
  };
  for (size_t m = 0; m < p.net.members.size(); ++m) {
    const CableMember& mem = p.net.members[m];
    const int a = p.row[mem.a], b = p.row[mem.b];
    if (a < 0 && b < 0) continue;
    Vec3 u;
    double length;
    const Hinge spring = member_spring(p, static_cast<int>(m), x, u, length);
    if (spring.force <= 0) continue;
    if (a >= 0) g.segment<3>(a) -= spring.force * u;
    if (b >= 0) g.segment<3>(b) += spring.force * u;
    // Axial stiffness along the rope, geometric stiffness t/L across it.
    const Eigen::Matrix3d uu = u * u.transpose();
    const Eigen::Matrix3d k = spring.stiffness * uu + spring.force / length * (Eigen::Matrix3d::Identity() - uu);
    add_block(a, a, k);
    add_block(b, b, k);
    add_block(a, b, -k);
    add_block(b, a, -k);
  }
  for (size_t i = 0; i < x.size(); ++i) {
    const int r = p.row[i];
    if (r < 0) continue;
    Vec3 n;
    const Hinge contact = contact_spring(p, x[i], n);
    g.segment<3>(r) -= p.net.nodes[i].load + contact.force * n;
    if (contact.stiffness > 0) add_block(r, r, contact.stiffness * n * n.transpose());
  }
  h.resize(p.rows, p.rows);
  h.setFromTriplets(entries.begin(), entries.end());
}

double largest_per_node(const Eigen::VectorXd& v) {
  double worst = 0;
  for (int r = 0; r + 2 < v.size(); r += 3) worst = std::max(worst, v.segment<3>(r).norm());
  return worst;
}

// Damped Newton on Π over the moving nodes; true once every one balances within `tolerance`
// (or stalls within kStalled of it).
bool balance_moving_nodes(const Problem& p, double tolerance, double max_step, std::vector<Vec3>& x, int& steps) {
  if (p.rows == 0) return true;
  Eigen::SimplicialLDLT<SpMat> ldlt;
  Eigen::VectorXd g;
  SpMat h;
  // Levenberg–Marquardt: where the net is floppy (slack ropes) Newton's step is long and the
  // line search cuts it down; damping that grows then, and shrinks after full steps, keeps such
  // steps short and the rest quadratic.
  const double least_damping = 1e-12 * p.contact_stiffness;
  double damping = least_damping;
  for (int it = 0; it < kNewtonSteps; ++it) {
    gradient_and_hessian(p, x, g, h);
    const double worst = largest_per_node(g);
    if (worst <= tolerance) return true;
    ++steps;
    for (int k = 0; k < p.rows; ++k) h.coeffRef(k, k) += damping;
    ldlt.compute(h);
    if (ldlt.info() != Eigen::Success) return false;
    Eigen::VectorXd dx = ldlt.solve(-g);
    const double longest = largest_per_node(dx);
    if (longest > max_step) dx *= max_step / longest;
    const double e0 = energy(p, x), slope = g.dot(dx);
    if (slope >= 0) return worst <= kStalled * tolerance;
    std::vector<Vec3> trial = x;
    double step = 1;
    for (; step > 1e-10; step *= 0.5) {
      for (size_t i = 0; i < x.size(); ++i)
        if (p.row[i] >= 0) trial[i] = x[i] + step * dx.segment<3>(p.row[i]);
      if (energy(p, trial) <= e0 + 1e-4 * step * slope) break;
    }
    if (step <= 1e-10) return worst <= kStalled * tolerance;
    x = std::move(trial);
    damping = step < 1 ? std::min(damping * 10, p.contact_stiffness) : std::max(least_damping, damping / 4);
  }
  gradient_and_hessian(p, x, g, h);
  return largest_per_node(g) <= kStalled * tolerance;
}

void number_unknowns(Problem& p) {
  p.rows = 0;
  for (size_t i = 0; i < p.state.size(); ++i) {
    p.row[i] = p.state[i] == NodeState::kMoving ? p.rows : -1;
    if (p.row[i] >= 0) p.rows += 3;
  }
}

}  // namespace

bool find_lifted_form(const SurfaceDistance& distance, const FormFindingOptions& opt, const std::vector<double>& rest,
                      CableNetwork& net, std::vector<Vec3>& positions, FormFindingStats* stats) {
  FormFindingStats local;
  FormFindingStats& st = stats ? *stats : local;
  const int n = static_cast<int>(net.nodes.size());
  if (positions.size() != net.nodes.size() || rest.size() != net.members.size()) return false;
  double scale = 0, stiffest = opt.axial_stiffness;
  for (const CableNode& node : net.nodes) scale = std::max(scale, node.load.norm());
  if (scale <= 0) return true;
  for (double l : rest) stiffest = std::max(stiffest, opt.axial_stiffness / l);
  Problem p{net, rest, distance, opt.axial_stiffness, opt.clearance, 1e3 * stiffest, std::vector<NodeState>(n),
            std::vector<int>(n, -1), 0};
  const double tolerance = 1e-7 * scale;  // the QP afterwards balances to 1e-6 of the load
  std::vector<std::vector<int>> members_at(n);
  for (size_t m = 0; m < net.members.size(); ++m) {
    members_at[net.members[m].a].push_back(static_cast<int>(m));
    members_at[net.members[m].b].push_back(static_cast<int>(m));
  }
  for (int i = 0; i < n; ++i)
    p.state[i] = net.nodes[i].fixed             ? NodeState::kFixed
                 : net.nodes[i].reactions.empty() ? NodeState::kMoving
                                                  : NodeState::kResting;
  std::vector<char> landed(n, 0);  // a node that came down rests for good (no flicker)
  bool balanced = false;
  for (st.rounds = 0; st.rounds < opt.max_rounds; ++st.rounds) {
    number_unknowns(p);
    balanced = balance_moving_nodes(p, tolerance, opt.step, positions, st.newton_steps);
    if (!balanced) break;
    bool changed = false;
    for (int i = 0; i < n; ++i) {
      if (p.state[i] == NodeState::kFixed || landed[i]) continue;
      const Vec3 f = rope_force_on(p, i, positions, members_at);
      // A resting node no rope pulls on (most of them, far from the lift) needs no look.
      if (p.state[i] == NodeState::kResting && f.norm() <= tolerance) continue;
      Vec3 normal;
      const double pressure = contact_spring(p, positions[i], normal).force;
      if (p.state[i] == NodeState::kMoving && pressure > tolerance) {
        p.state[i] = NodeState::kResting;  // came down on the object: it rests where it landed
        net.nodes[i].reactions = friction_pyramid(normal, opt.friction, f);
        landed[i] = 1;
        ++st.landed;
        changed = true;
      } else if (p.state[i] == NodeState::kResting && f.dot(normal) > tolerance) {
        p.state[i] = NodeState::kMoving;  // pulled off the object
        net.nodes[i].reactions.clear();
        ++st.freed;
        changed = true;
      }
    }
    if (!changed) break;
  }
  st.converged = balanced && st.rounds < opt.max_rounds;
  for (int i = 0; i < n; ++i)
    if (p.state[i] == NodeState::kMoving) net.nodes[i].reactions.clear();
  for (CableMember& m : net.members) {
    const Vec3 chord = positions[m.b] - positions[m.a];
    m.direction_at_a = chord.norm() > 0 ? Vec3(chord.normalized()) : Vec3::Zero();
    m.direction_at_b = -m.direction_at_a;
  }
  return st.converged;
}

}  // namespace ropenet::detail
