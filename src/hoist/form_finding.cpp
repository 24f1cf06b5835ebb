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
// where it landed. Sliding with friction is not followed (a node pulled along the surface
// beyond its friction stays, and the QP then says the pair slips); what is, for pairs that do
// not hold so, is the whole net sliding on a frictionless object (`FormFindingOptions::sliding`,
// `slide` below): a balance that any friction admits. See docs/decisions/031-whole-net-slide.md.
#include "hoist/detail/form_finding.h"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>

#include "ropenet/core/shortest_rope.h"

namespace ropenet::detail {
namespace {

using SpMat = Eigen::SparseMatrix<double>;

// Newton-step budgets (counts, so the result does not depend on the machine). A lift settles
// in far fewer than kNewtonSteps. A slide (the whole net on a frictionless object) either settles
// — measured on the development inputs: within 60–250 steps over all its rounds — or stalls well
// short of balance at a mechanism of the net, where more steps settle nothing more; kSlideSteps
// is above the slowest settling slide seen. A slide whose residual has not halved in
// kSlidePatience steps of a round is stalled and gives up there: no slide that settled went so
// long without halving, and those that did not settle spent 35–60 % of their steps after it
// (docs/decisions/034-hoist-stage-time.md).
constexpr int kNewtonSteps = 200;
constexpr int kSlideSteps = 300;
constexpr int kSlidePatience = 100;
// Newton may stall short of its tolerance; that close, the QP on the found geometry settles
// the last digits (or says the pair does not hold).
constexpr double kStalled = 100;
constexpr double kLeastMove = 1e-12;   // unit frame: a Newton step shorter than this is a stall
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
  // Sliding: nodes held on the offset surface, whose contact is that constraint, not a spring.
  const std::vector<char>* held_on = nullptr;
  bool springs_at(size_t i) const { return row[i] >= 0 && !(held_on && (*held_on)[i]); }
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
    e -= p.net.nodes[i].load.dot(x[i]);
    Vec3 n;
    if (p.springs_at(i)) e += contact_spring(p, x[i], n).energy;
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
    if (!p.springs_at(i)) {
      g.segment<3>(r) -= p.net.nodes[i].load;
      continue;
    }
    Vec3 n;
    const Hinge contact = contact_spring(p, x[i], n);
    g.segment<3>(r) -= p.net.nodes[i].load + contact.force * n;
    if (contact.stiffness > 0) add_block(r, r, contact.stiffness * n * n.transpose());
  }
  h.resize(p.rows, p.rows);
  h.setFromTriplets(entries.begin(), entries.end());
}

// Each member pulls along its chord at the found positions.
void align_members(CableNetwork& net, const std::vector<Vec3>& positions) {
  for (CableMember& m : net.members) {
    const Vec3 chord = positions[m.b] - positions[m.a];
    m.direction_at_a = chord.norm() > 0 ? Vec3(chord.normalized()) : Vec3::Zero();
    m.direction_at_b = -m.direction_at_a;
  }
}

void number_unknowns(Problem& p) {
  p.rows = 0;
  for (size_t i = 0; i < p.state.size(); ++i) {
    p.row[i] = p.state[i] == NodeState::kMoving ? p.rows : -1;
    if (p.row[i] >= 0) p.rows += 3;
  }
}

// Sliding on a frictionless object. A node on it moves in its offset surface — two unknowns,
// its tangent plane's, and put back on the surface after each step (a contact spring alone
// would make every tangential Newton step on a curved face dig in by its curvature) — until its
// ropes pull it off; the others move freely, a contact spring catching one that lands.
struct Sliding {
  std::vector<char> on;                                // rests on the object
  std::vector<Vec3> normal;                            // of the offset surface, where it does
  std::vector<Eigen::Matrix<double, 3, 2>> tangents;  // of the tangent plane there
  std::vector<int> column;                             // first reduced unknown, -1 if fixed
  int columns = 0;
};

// x put on the offset surface at `clearance`; `normal` is the surface's there.
Vec3 put_on(const SurfaceDistance& distance, const Vec3& x, double clearance, Vec3& normal) {
  const SurfaceDistance::Query q = distance.query(x);
  normal = offset_normal(q, x);
  const Vec3 on = q.closest + clearance * normal;
  // In a concave corner one projection may land short of the clearance.
  if (distance.query(on).signed_distance >= clearance - 1e-9) return on;
  const Vec3 out = distance.push_out(on, clearance);
  normal = offset_normal(distance.query(out), out);
  return out;
}

void number_sliding_unknowns(const Problem& p, Sliding& s) {
  s.columns = 0;
  for (size_t i = 0; i < s.on.size(); ++i) {
    s.column[i] = p.row[i] < 0 ? -1 : s.columns;
    if (p.row[i] < 0) continue;
    if (s.on[i]) {
      const Vec3& n = s.normal[i];
      const Vec3 t1 = n.unitOrthogonal(), t2 = n.cross(t1);
      s.tangents[i].col(0) = t1;
      s.tangents[i].col(1) = t2;
    }
    s.columns += s.on[i] ? 2 : 3;
  }
}

// The map from reduced unknowns to the moving nodes' displacements.
SpMat sliding_basis(const Problem& p, const Sliding& s) {
  std::vector<Eigen::Triplet<double>> entries;
  for (size_t i = 0; i < s.column.size(); ++i) {
    const int r = p.row[i], c = s.column[i];
    if (r < 0) continue;
    for (int k = 0; k < 3; ++k) {
      if (!s.on[i]) entries.emplace_back(r + k, c + k, 1.0);
      else
        for (int j = 0; j < 2; ++j) entries.emplace_back(r + k, c + j, s.tangents[i](k, j));
    }
  }
  SpMat t(p.rows, s.columns);
  t.setFromTriplets(entries.begin(), entries.end());
  return t;
}

double largest_reduced(const Sliding& s, const Eigen::VectorXd& v) {
  double worst = 0;
  for (size_t i = 0; i < s.column.size(); ++i)
    if (s.column[i] >= 0) worst = std::max(worst, v.segment(s.column[i], s.on[i] ? 2 : 3).norm());
  return worst;
}

// Damped Newton on Π over the moving nodes, in the reduced unknowns (3 for a node off the
// object, 2 for one held on it); true once every node balances along the surface (on it) or
// wholly (off it) within `tolerance`, or stalls within kStalled of it — also after `budget`
// steps if `stall_at_budget_holds`. With a `patience`, false once the largest residual has not
// halved for that many steps. `least` (if given): the least largest residual met.
bool damped_newton(const Problem& p, Sliding& s, double tolerance, double max_step, std::vector<Vec3>& x, int& steps,
                   int budget, bool stall_at_budget_holds, int patience = 0, double* least = nullptr) {
  const int last = steps + budget;
  double halved_to = INFINITY;  // the residual when it last halved, at step `halved_at`
  int halved_at = steps;
  if (least) *least = INFINITY;
  Eigen::SimplicialLDLT<SpMat> ldlt;
  Eigen::VectorXd g;
  SpMat h;
  // Levenberg–Marquardt: where the net is floppy (slack ropes) Newton's step is long and the
  // line search cuts it down; damping that grows then, and shrinks after full steps, keeps such
  // steps short and the rest quadratic.
  const double least_damping = 1e-12 * p.contact_stiffness;
  double damping = least_damping;
  while (steps < last) {
    number_sliding_unknowns(p, s);
    const SpMat t = sliding_basis(p, s);
    gradient_and_hessian(p, x, g, h);
    const Eigen::VectorXd gr = t.transpose() * g;
    const double worst = largest_reduced(s, gr);
    if (least) *least = std::min(*least, worst);
    if (worst <= tolerance) return true;
    if (worst < 0.5 * halved_to) halved_to = worst, halved_at = steps;
    if (patience > 0 && steps - halved_at > patience) return false;
    ++steps;
    SpMat hr = t.transpose() * h * t;
    for (int k = 0; k < s.columns; ++k) hr.coeffRef(k, k) += damping;
    ldlt.compute(hr);
    if (ldlt.info() != Eigen::Success) return false;
    Eigen::VectorXd dr = ldlt.solve(-gr);
    const double longest = largest_reduced(s, dr);
    if (longest < kLeastMove) return worst <= kStalled * tolerance;
    if (longest > max_step) dr *= max_step / longest;
    const Eigen::VectorXd dx = t * dr;
    const double e0 = energy(p, x), slope = gr.dot(dr);
    if (slope >= 0) return worst <= kStalled * tolerance;
    std::vector<Vec3> trial = x, normals = s.normal;
    double step = 1;
    for (; step > 1e-10; step *= 0.5) {
      for (size_t i = 0; i < x.size(); ++i) {
        if (p.row[i] < 0) continue;
        trial[i] = x[i] + step * dx.segment<3>(p.row[i]);
        if (s.on[i]) trial[i] = put_on(p.distance, trial[i], p.clearance, normals[i]);
      }
      if (energy(p, trial) <= e0 + 1e-4 * step * slope) break;
    }
    if (step <= 1e-10) return worst <= kStalled * tolerance;
    x = std::move(trial);
    s.normal = std::move(normals);
    damping = step < 1 ? std::min(damping * 10, p.contact_stiffness) : std::max(least_damping, damping / 4);
  }
  if (!stall_at_budget_holds) return false;
  number_sliding_unknowns(p, s);
  gradient_and_hessian(p, x, g, h);
  return largest_reduced(s, sliding_basis(p, s).transpose() * g) <= kStalled * tolerance;
}

Sliding nothing_held(size_t n) {
  return {std::vector<char>(n, 0), std::vector<Vec3>(n, Vec3::Zero()), std::vector<Eigen::Matrix<double, 3, 2>>(n),
          std::vector<int>(n, -1), 0};
}

// Damped Newton on Π over the moving nodes, all of them free in 3D.
bool balance_moving_nodes(const Problem& p, double tolerance, double max_step, std::vector<Vec3>& x, int& steps) {
  if (p.rows == 0) return true;
  Sliding free = nothing_held(x.size());
  return damped_newton(p, free, tolerance, max_step, x, steps, kNewtonSteps, true);
}

// Every node free to slide, the object frictionless: the least energy is a balance that any
// friction admits. Nodes that rest on the object at it take its friction pyramid there.
bool slide(Problem& p, const FormFindingOptions& opt, double tolerance, const std::vector<std::vector<int>>& members_at,
           CableNetwork& net, std::vector<Vec3>& positions, FormFindingStats& st) {
  const size_t n = net.nodes.size();
  number_unknowns(p);
  Sliding s = nothing_held(n);
  p.held_on = &s.on;
  for (size_t i = 0; i < n; ++i) {
    s.on[i] = p.row[i] >= 0 && !net.nodes[i].reactions.empty();
    if (s.on[i]) positions[i] = put_on(p.distance, positions[i], p.clearance, s.normal[i]);
  }
  // Normal push of the object on a node resting on it (negative: its ropes pull it off).
  auto push_on = [&](size_t i, Vec3& normal) {
    normal = s.normal[i];
    return -rope_force_on(p, static_cast<int>(i), positions, members_at).dot(normal);
  };
  bool balanced = false;
  for (st.rounds = 0; st.rounds < opt.max_rounds; ++st.rounds) {
    double least = 0;
    balanced = damped_newton(p, s, tolerance, opt.step, positions, st.newton_steps, kSlideSteps - st.newton_steps, false,
                             kSlidePatience, &least);
    if (!balanced) {
      st.stalled_at = std::isfinite(least) ? least : 0;
      break;
    }
    bool changed = false;
    for (size_t i = 0; i < n; ++i) {
      if (p.row[i] < 0) continue;
      Vec3 normal;
      if (s.on[i] && push_on(i, normal) < -tolerance) {
        s.on[i] = 0;  // pulled off
        ++st.freed;
        changed = true;
      } else if (!s.on[i] && contact_spring(p, positions[i], normal).force > tolerance) {
        s.on[i] = 1;  // landed
        positions[i] = put_on(p.distance, positions[i], p.clearance, s.normal[i]);
        ++st.landed;
        changed = true;
      }
    }
    if (!changed) break;
  }
  st.converged = balanced && st.rounds < opt.max_rounds;
  for (size_t i = 0; i < n; ++i) {
    if (p.row[i] < 0) continue;
    Vec3 normal;
    const double pressure = s.on[i] ? std::max(0.0, push_on(i, normal)) : contact_spring(p, positions[i], normal).force;
    net.nodes[i].reactions.clear();
    if (pressure > tolerance)
      net.nodes[i].reactions = friction_pyramid(normal, opt.friction, rope_force_on(p, static_cast<int>(i), positions, members_at));
  }
  align_members(net, positions);
  p.held_on = nullptr;
  return st.converged;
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
    p.state[i] = net.nodes[i].fixed                              ? NodeState::kFixed
                 : opt.sliding || net.nodes[i].reactions.empty() ? NodeState::kMoving
                                                                  : NodeState::kResting;
  if (opt.sliding) return slide(p, opt, tolerance, members_at, net, positions, st);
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
  align_members(net, positions);
  p.held_on = nullptr;
  return st.converged;
}

}  // namespace ropenet::detail
