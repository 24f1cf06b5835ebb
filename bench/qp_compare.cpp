// Our interior-point QP (src/backends/qp/qp.h) against ALGLIB's QP solvers on cable-statics-like
// problems (DESIGN §3 "Hoist plan"): time per solve, iterations, agreement of the objectives, and
// whether infeasible problems (a net that would slip) are recognised — judged against GLPK's
// simplex on the least-residual LP (the project's MILP backend).
//
//   build/bench/qp_compare [instances=20] [repeats=5] [alglib_eps=1e-9]
//
// A problem: K ≈ 25, 50, 100 knots on a sphere of radius 0.5 m, joined by a random 4-regular
// net of short ropes (the medial graph of the convex hull of random points: four ropes in an X
// at every knot; straight chords; tension t ≥ 0, cost ½ (L/EA) t²); per knot 4–8 friction-
// pyramid generators n + μ tₖ (force ≥ 0, no cost); two slings from two mirrored knots 25° from
// the top to the lift point 0.3 m above the top; the hook balances the weight. Rows: 3 per knot,
// 3 for the hook, and (the "+moments" variant) 3 for the moment balance of the object about its
// centre of gravity. (A uniformly random 4-regular graph is no good: many knots have all their
// ropes on one side, such a net carries no load and nearly every instance is infeasible.)
// "cap": the surface touches the net only above z = 0.35 R (as if it had slid up the object),
// where no generator can push down on the object, so it cannot be held: infeasible.
//
// ALGLIB (GPL-2+, libalglib-dev) is used only when the build found it (ROPENET_HAVE_ALGLIB).
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "backends/milp/milp.h"
#include "ropenet/core/rng.h"
#include "backends/qp/qp.h"

#ifdef ROPENET_HAVE_ALGLIB
#include <optimization.h>
#endif

namespace {

using Eigen::Vector3d;
using Eigen::VectorXd;
using ropenet::QpResult;
using ropenet::QpStatus;
using ropenet::Rng;
using ropenet::SparseQp;

constexpr double kRadius = 0.5;          // m
constexpr double kLiftHeight = 0.3;      // m above the top
constexpr double kFriction = 0.3;
constexpr double kAxialStiffness = 1.6e5;  // EA of a 10 mm nylon rope, N
constexpr double kWeight = 1.0e4;        // N, a 0.5 m stone ball
constexpr double kCapHeight = 0.35;      // "cap": the surface touches the net only above this z/R
// Jitter of the net's points, in point spacings. More jitter, more knots with their ropes all
// on one side, more nets that slip: at K ≈ 100 about 25 % slip at 0.05, 35 % at 0.1, 65 % at 0.15.
constexpr double kJitter = 0.1;

// ---- problem generator ---------------------------------------------------------------------

Vector3d random_on_sphere(Rng& rng) {
  for (;;) {
    const Vector3d p(rng.normal(), rng.normal(), rng.normal());
    if (p.norm() > 1e-9) return p.normalized();
  }
}

using Edge = std::pair<int, int>;

/// Faces of the convex hull of points on the unit sphere (brute force: a triple is a face when
/// every other point lies below its plane), oriented outwards.
std::vector<std::array<int, 3>> hull_faces(const std::vector<Vector3d>& p) {
  const int v = static_cast<int>(p.size());
  std::vector<std::array<int, 3>> faces;
  for (int i = 0; i < v; ++i)
    for (int j = i + 1; j < v; ++j)
      for (int k = j + 1; k < v; ++k) {
        Vector3d normal = (p[j] - p[i]).cross(p[k] - p[i]);
        if (normal.dot(p[i]) < 0) normal = -normal;
        bool face = true;
        for (int l = 0; l < v && face; ++l)
          face = l == i || l == j || l == k || normal.dot(p[l] - p[i]) < 0;
        if (face) faces.push_back(normal.dot((p[j] - p[i]).cross(p[k] - p[i])) > 0
                                      ? std::array<int, 3>{i, j, k}
                                      : std::array<int, 3>{i, k, j});
      }
  return faces;
}

/// Evenly spread points on the unit sphere (a Fibonacci lattice), randomly turned and jittered.
std::vector<Vector3d> spread_points(int count, Rng& rng) {
  const Eigen::Matrix3d turn =
      Eigen::Quaterniond(rng.normal(), rng.normal(), rng.normal(), rng.normal())
          .normalized()
          .toRotationMatrix();
  const double spacing = std::sqrt(4 * M_PI / count), golden = M_PI * (3 - std::sqrt(5.0));
  std::vector<Vector3d> p(count);
  for (int i = 0; i < count; ++i) {
    const double z = 1 - (2 * i + 1.0) / count, r = std::sqrt(1 - z * z);
    const Vector3d lattice(r * std::cos(golden * i), r * std::sin(golden * i), z);
    p[i] = (turn * lattice + kJitter * spacing * random_on_sphere(rng)).normalized();
  }
  return p;
}

/// A rope net as a 4-regular graph: the medial graph of the hull of `vertices` points spread
/// over the sphere. Knots sit on the hull's edges (their midpoints pushed out onto the sphere);
/// in each triangle a knot is tied to the knots of the triangle's two other edges, so every knot
/// has four ropes in an X, as on a real net. (Uniformly random points make obtuse triangles,
/// whose knots have all four ropes on one side: such nets nearly always slip.)
std::vector<Edge> medial_net(int vertices, Rng& rng, std::vector<Vector3d>& knots) {
  const std::vector<Vector3d> p = spread_points(vertices, rng);
  std::map<Edge, int> knot_of;
  auto knot = [&](int a, int b) {
    const Edge key(std::min(a, b), std::max(a, b));
    auto [it, inserted] = knot_of.emplace(key, static_cast<int>(knots.size()));
    if (inserted) knots.push_back((p[a] + p[b]).normalized());
    return it->second;
  };
  std::vector<Edge> ropes;
  for (const auto& f : hull_faces(p)) {
    const int k[3] = {knot(f[0], f[1]), knot(f[1], f[2]), knot(f[2], f[0])};
    for (int e = 0; e < 3; ++e) ropes.emplace_back(k[e], k[(e + 1) % 3]);
  }
  return ropes;
}

struct ProblemBuilder {
  int rows = 0;
  std::vector<Eigen::Triplet<double>> entries;
  std::vector<double> q;

  int add_column(double cost) {
    q.push_back(cost);
    return static_cast<int>(q.size()) - 1;
  }
  void add(int row, int col, const Vector3d& v) {
    for (int k = 0; k < 3; ++k)
      if (v[k] != 0) entries.emplace_back(row + k, col, v[k]);
  }
};

struct Case {
  std::string variant;
  int knots = 0;
  SparseQp qp;
};

Case make_case(const std::string& variant, int knots, std::uint64_t seed) {
  Rng rng(seed);
  const bool cap = variant == "cap", moments = variant == "+moments";
  std::vector<Vector3d> normal;  // of the sphere at each knot
  const std::vector<Edge> edges = medial_net((knots + 6 + 1) / 3, rng, normal);
  knots = static_cast<int>(normal.size());

  // Anchors: the planner picks pairs whose triangle with the lift point holds the plumb line and
  // whose slings rise at 45°–60°; two slings balance the hook only if that triangle is vertical.
  // So: the knot nearest a point 25° from the top, and on the far side the knot nearest the
  // vertical plane through it and the plumb line, turned about the plumb line into that plane
  // (a small move: moving a knot far would leave its ropes on one side).
  const double polar = 25 * M_PI / 180, phi = rng.uniform(0, 2 * M_PI);
  const Vector3d spot(std::sin(polar) * std::cos(phi), std::sin(polar) * std::sin(phi),
                      std::cos(polar));
  int first = 0;
  for (int i = 0; i < knots; ++i)
    if ((normal[i] - spot).norm() < (normal[first] - spot).norm()) first = i;
  const Eigen::Vector2d side = normal[first].head<2>().normalized();
  int second = -1;
  double best = INFINITY;
  for (int i = 0; i < knots; ++i) {
    const Eigen::Vector2d h = normal[i].head<2>();
    const double off_plane = std::abs(h.x() * side.y() - h.y() * side.x());
    if (h.dot(side) < 0 && normal[i].z() > 0.5 && off_plane < best)
      second = i, best = off_plane;
  }
  const double r2 = normal[second].head<2>().norm();
  normal[second].head<2>() = -r2 * side;

  ProblemBuilder pb;
  pb.rows = 3 * knots + 3 + (moments ? 3 : 0);
  const int hook = 3 * knots, moment = 3 * knots + 3;
  auto at = [&](int i) { return Vector3d(kRadius * normal[i]); };
  for (auto [i, j] : edges) {  // a rope pulls both its knots towards each other
    const Vector3d d = at(j) - at(i);
    const int col = pb.add_column(d.norm() / kAxialStiffness);
    pb.add(3 * i, col, d.normalized());
    pb.add(3 * j, col, -d.normalized());
  }
  for (int i = 0; i < knots; ++i) {  // the surface pushes out, friction within the pyramid
    const Vector3d n = normal[i];
    if (cap && n.z() < kCapHeight) continue;
    const Vector3d t1 = n.unitOrthogonal(), t2 = n.cross(t1);
    const int generators = 4 + static_cast<int>(rng.below(5));
    const double phase = rng.uniform(0, 2 * M_PI);
    for (int g = 0; g < generators; ++g) {
      const double angle = phase + 2 * M_PI * g / generators;
      const Vector3d dir = n + kFriction * (std::cos(angle) * t1 + std::sin(angle) * t2);
      const int col = pb.add_column(0.0);
      pb.add(3 * i, col, dir);
      if (moments) pb.add(moment, col, at(i).cross(-dir));  // the knot pushes the object back
    }
  }
  const Vector3d lift(0, 0, kRadius + kLiftHeight);
  for (int anchor : {first, second}) {
    const Vector3d d = lift - at(anchor);
    const int col = pb.add_column(d.norm() / kAxialStiffness);
    pb.add(3 * anchor, col, d.normalized());
    pb.add(hook, col, d.normalized());
  }

  Case c{variant, knots, {}};
  const int n = static_cast<int>(pb.q.size());
  c.qp.q = Eigen::Map<VectorXd>(pb.q.data(), n);
  c.qp.c = VectorXd::Zero(n);
  c.qp.A.resize(pb.rows, n);
  c.qp.A.setFromTriplets(pb.entries.begin(), pb.entries.end());
  c.qp.b = VectorXd::Zero(pb.rows);
  c.qp.b[hook + 2] = kWeight;
  return c;
}

// ---- the solvers under test ----------------------------------------------------------------

struct Outcome {
  bool optimal = false;
  bool infeasible = false;  // the solver says the net slips
  double objective = 0, residual = 0;
  int iterations = 0;
};

double residual_of(const SparseQp& p, const VectorXd& x) {  // max |A x − b| / max(1, max |b|)
  return (p.A * x - p.b).lpNorm<Eigen::Infinity>() / std::max(1.0, p.b.lpNorm<Eigen::Infinity>());
}

Outcome solve_ours(const SparseQp& p) {
  const QpResult r = ropenet::solve_qp(p);
  Outcome o;
  o.optimal = r.status == QpStatus::kOptimal;
  o.infeasible = r.status == QpStatus::kInfeasible;
  o.objective = r.objective;
  o.residual = r.equality_residual;
  o.iterations = r.iterations;
  return o;
}

#ifdef ROPENET_HAVE_ALGLIB
enum class Algo { kSparseIpm, kDenseIpm, kBleic };
double g_alglib_eps = 1e-9;  // ALGLIB's IPM stopping tolerance (its scaled units)

Outcome solve_alglib(const SparseQp& p, Algo algo) {
  const int n = static_cast<int>(p.A.cols()), m = static_cast<int>(p.A.rows());
  alglib::minqpstate state;
  alglib::minqpcreate(n, state);
  alglib::sparsematrix quadratic;
  alglib::sparsecreate(n, n, n, quadratic);
  for (int i = 0; i < n; ++i) alglib::sparseset(quadratic, i, i, p.q[i]);
  alglib::sparseconverttocrs(quadratic);
  alglib::minqpsetquadratictermsparse(state, quadratic, true);
  alglib::real_1d_array linear, scale, x;
  linear.setlength(n);
  scale.setlength(n);
  const double force_scale = std::max(1.0, p.b.lpNorm<Eigen::Infinity>());
  for (int i = 0; i < n; ++i) {
    linear[i] = p.c[i];
    scale[i] = force_scale;  // forces are of the order of the weight
  }
  alglib::minqpsetlinearterm(state, linear);
  alglib::minqpsetbcall(state, 0.0, alglib::fp_posinf);
  alglib::sparsematrix constraints;  // [A | b]
  alglib::sparsecreate(m, n + 1, static_cast<int>(p.A.nonZeros()) + m, constraints);
  for (int j = 0; j < n; ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(p.A, j); it; ++it)
      alglib::sparseset(constraints, it.row(), j, it.value());
  for (int i = 0; i < m; ++i)
    if (p.b[i] != 0) alglib::sparseset(constraints, i, n, p.b[i]);
  alglib::sparseconverttocrs(constraints);
  alglib::integer_1d_array kinds;
  kinds.setlength(m);
  for (int i = 0; i < m; ++i) kinds[i] = 0;  // equality
  alglib::minqpsetlcsparse(state, constraints, kinds, m);
  alglib::minqpsetscale(state, scale);
  switch (algo) {
    case Algo::kSparseIpm: alglib::minqpsetalgosparseipm(state, g_alglib_eps); break;
    case Algo::kDenseIpm: alglib::minqpsetalgodenseipm(state, g_alglib_eps); break;
    case Algo::kBleic: alglib::minqpsetalgobleic(state, 0, 0, 0, 0); break;
  }
  alglib::minqpoptimize(state);
  alglib::minqpreport report;
  alglib::minqpresults(state, x, report);

  Outcome o;
  VectorXd xs(n);
  for (int i = 0; i < n; ++i) xs[i] = x[i];
  const int code = static_cast<int>(report.terminationtype);
  o.optimal = code > 0;
  o.infeasible = code == -3 || code == -2;
  o.objective = 0.5 * xs.dot(p.q.cwiseProduct(xs)) + p.c.dot(xs);
  o.residual = residual_of(p, xs);
  o.iterations = static_cast<int>(report.inneriterationscount + report.outeriterationscount);
  return o;
}
#endif

// ---- ground truth: does the net slip? --------------------------------------------------

/// GLPK's simplex on min t s.t. −t ≤ (A x − b)ᵢ ≤ t, x ≥ 0: the least residual any x ≥ 0 leaves,
/// in the QP's measure, max |A x − b| / max(1, max |b|). The QP calls a net slipping above its
/// feasibility tolerance, 1e-7.
double least_residual(const SparseQp& p) {
  namespace milp = ropenet::milp;
  milp::Problem lp;
  lp.maximize = false;
  const int n = static_cast<int>(p.A.cols()), m = static_cast<int>(p.A.rows());
  for (int j = 0; j < n; ++j) lp.add_variable({0, 1e300, 0.0, false, ""});
  const int t = lp.add_variable({0, 1e300, 1.0, false, "t"});
  std::vector<milp::Row> below(m), above(m);  // A x − t ≤ b,  A x + t ≥ b
  for (int i = 0; i < m; ++i) {
    below[i] = {{{t, -1.0}}, -1e300, p.b[i], ""};
    above[i] = {{{t, 1.0}}, p.b[i], 1e300, ""};
  }
  for (int j = 0; j < n; ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(p.A, j); it; ++it) {
      below[it.row()].terms.emplace_back(j, it.value());
      above[it.row()].terms.emplace_back(j, it.value());
    }
  for (int i = 0; i < m; ++i) {
    lp.add_row(std::move(below[i]));
    lp.add_row(std::move(above[i]));
  }
  const milp::Solution s = milp::solve(lp);
  return s.status == milp::Status::kOptimal
             ? s.objective / std::max(1.0, p.b.lpNorm<Eigen::Infinity>())
             : NAN;
}

// ---- measurement ---------------------------------------------------------------------------

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t h = v.size() / 2;
  return v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]);
}

template <class Solve>
std::pair<Outcome, double> timed(Solve solve, int repeats) {  // outcome, median ms
  std::vector<double> ms;
  Outcome o;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    o = solve();
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                     .count());
  }
  return {o, median(ms)};
}

struct Instance {
  Case c;
  bool slips = false;       // by GLPK: the least residual is above 10× the tolerance
  bool borderline = false;  // within 10× of the tolerance either way: no verdict
  double reference = NAN;   // our objective where the net holds
};

/// One solver over one set of instances.
struct Row {
  std::vector<double> ms_holds, ms_slips, iterations;
  int right = 0, wrong = 0, undecided = 0, borderline = 0;  // status against GLPK's verdict
  double worst_residual = 0;  // over the solves reported optimal
  double worst_gap = 0;       // |f − f_ours| / |f_ours| where the net holds and both are optimal

  void add(const Instance& in, const Outcome& o, double ms) {
    (in.slips ? ms_slips : ms_holds).push_back(ms);
    iterations.push_back(o.iterations);
    if (in.borderline) ++borderline;
    else if (!o.optimal && !o.infeasible) ++undecided;
    else if (o.infeasible == in.slips) ++right;
    else ++wrong;
    if (o.optimal) worst_residual = std::max(worst_residual, o.residual);
    if (o.optimal && !in.slips && !in.borderline && std::isfinite(in.reference))
      worst_gap = std::max(worst_gap, std::abs(o.objective - in.reference) / std::abs(in.reference));
  }
};

void print_header() {
  std::printf("%-8s %3s %4s %4s  %-17s %8s %8s %6s  %-15s %9s %9s\n", "variant", "K", "m", "n",
              "solver", "ms holds", "ms slips", "iters", "right/wrong/?/b", "residual", "obj gap");
}

void print_row(const char* solver, const Case& c, const Row& r) {
  std::printf("%-8s %3d %4ld %4ld  %-17s %8.3f %8.3f %6.0f  %3d/%2d/%2d/%2d   %9.1e %9.1e\n",
              c.variant.c_str(), c.knots, static_cast<long>(c.qp.A.rows()),
              static_cast<long>(c.qp.A.cols()), solver, median(r.ms_holds), median(r.ms_slips),
              median(r.iterations), r.right, r.wrong, r.undecided, r.borderline, r.worst_residual,
              r.worst_gap);
  std::fflush(stdout);
}

std::vector<Instance> make_instances(const std::string& variant, int knots, int count) {
  std::vector<Instance> out;
  const std::uint64_t salt = variant == "cap" ? 7919 : variant == "+moments" ? 104729 : 0;
  for (int i = 0; i < count; ++i) {
    Instance in{make_case(variant, knots, 1000 * knots + i + salt)};
    const double least = least_residual(in.c.qp);
    in.slips = !(least <= 1e-6);
    in.borderline = least > 1e-8 && least < 1e-6;
    out.push_back(std::move(in));
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const int instances = argc > 1 ? std::atoi(argv[1]) : 20;
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 5;
#ifdef ROPENET_HAVE_ALGLIB
  if (argc > 3) g_alglib_eps = std::atof(argv[3]);
  std::printf("ALGLIB (libalglib-dev), IPM eps %g\n", g_alglib_eps);
#endif
  std::printf(
      "%d instances per row; ms: median over the instances (where the net holds / slips, by\n"
      "GLPK's simplex) of the median of %d solves; iters: median; right/wrong/?/b: status against\n"
      "GLPK (?: no verdict, as an iteration limit; b: borderline, GLPK's least residual within\n"
      "10x of the 1e-7 tolerance, not judged); residual: largest max|Ax - b|/max|b| of the\n"
      "solves reported optimal; obj gap: largest |f - f_ours|/|f_ours| where the net holds.\n\n",
      instances, repeats);
  print_header();
  for (const std::string variant : {"sphere", "+moments", "cap"})
    for (int knots : {25, 50, 100}) {
      std::vector<Instance> set = make_instances(variant, knots, instances);
      Row ours;
      for (Instance& in : set) {
        auto [o, t] = timed([&] { return solve_ours(in.c.qp); }, repeats);
        if (o.optimal) in.reference = o.objective;
        ours.add(in, o, t);
      }
      print_row("ours (IPM)", set[0].c, ours);
#ifdef ROPENET_HAVE_ALGLIB
      const std::pair<const char*, Algo> algos[] = {
          {"alglib sparse-IPM", Algo::kSparseIpm},
          {"alglib dense-IPM", Algo::kDenseIpm},
          {"alglib BLEIC", Algo::kBleic}};
      for (auto [name, algo] : algos) {
        if (algo == Algo::kBleic && knots > 25) continue;  // seconds per solve beyond
        Row row;
        for (const Instance& in : set) {
          auto [o, t] = timed([&] { return solve_alglib(in.c.qp, algo); },
                              algo == Algo::kSparseIpm ? repeats : 1);
          row.add(in, o, t);
        }
        print_row(name, set[0].c, row);
      }
#endif
    }
#ifndef ROPENET_HAVE_ALGLIB
  std::printf("\n(ALGLIB not found at build time: install libalglib-dev and re-run cmake)\n");
#endif
  return 0;
}
