// Rules for the knots the selection may form (see the header): rows of the 0/1 program.
#include "network/detail/knot_rules.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <unordered_map>

#include "ropenet/core/aabb_tree.h"
#include "ropenet/core/knot_geometry.h"

namespace ropenet::network_detail {
namespace {

// A node's "formed" indicator as Σ terms + constant (a lower bound that is exact for 0/1
// choices); an empty node (nothing could form it) has no terms and constant 0.
struct Formation {
  std::map<int, double> terms;
  double constant = 0;
  bool crossing = false;  // formed when all its curves are chosen (an AND), not when one is
};

std::vector<Formation> formations(const CurveNetwork& net) {
  std::vector<Formation> f(net.nodes.size());
  std::vector<std::map<int, std::map<int, double>>> sides(net.nodes.size());  // node → side → candidate → count
  for (int c = 0; c < static_cast<int>(net.candidates.size()); ++c) {
    const Candidate& cd = net.candidates[c];
    sides[cd.start_node][cd.start_side][c] += 1;
    sides[cd.end_node][cd.end_side][c] += 1;
  }
  for (size_t n = 0; n < net.nodes.size(); ++n) {
    const Node& node = net.nodes[n];
    if (node.kind == NodeKind::kLoopCrossing) {
      f[n].constant = 1;
    } else if (node.kind == NodeKind::kLoopNode) {
      const int ending = net.ending_side[node.loop[0]];
      const int side = ending != 0 ? -ending : (sides[n].count(+1) ? +1 : -1);
      if (sides[n].count(side)) f[n].terms = sides[n].at(side);
    }
  }
  for (const Crossing& x : net.crossings) {
    f[x.node].terms[x.curve[0]] += 1;
    f[x.node].terms[x.curve[1]] += 1;
    f[x.node].constant = -1;
    f[x.node].crossing = true;
  }
  return f;
}

// Index pairs of points closer than `radius`, each pair once (i < j), in a uniform grid.
std::vector<std::pair<int, int>> close_pairs(const std::vector<Vec3>& points, double radius) {
  struct CellHash {
    size_t operator()(const Eigen::Vector3i& c) const {
      return (static_cast<size_t>(c.x()) * 73856093u) ^ (static_cast<size_t>(c.y()) * 19349663u) ^
             (static_cast<size_t>(c.z()) * 83492791u);
    }
  };
  struct CellEq {
    bool operator()(const Eigen::Vector3i& a, const Eigen::Vector3i& b) const { return a == b; }
  };
  const auto cell_of = [radius](const Vec3& p) {
    return Eigen::Vector3i(static_cast<int>(std::floor(p.x() / radius)), static_cast<int>(std::floor(p.y() / radius)),
                           static_cast<int>(std::floor(p.z() / radius)));
  };
  std::unordered_map<Eigen::Vector3i, std::vector<int>, CellHash, CellEq> grid;
  for (int i = 0; i < static_cast<int>(points.size()); ++i) grid[cell_of(points[i])].push_back(i);
  std::vector<std::pair<int, int>> pairs;
  for (int i = 0; i < static_cast<int>(points.size()); ++i) {
    const Eigen::Vector3i c = cell_of(points[i]);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = grid.find(c + Eigen::Vector3i(dx, dy, dz));
          if (it == grid.end()) continue;
          for (int j : it->second)
            if (j > i && (points[j] - points[i]).norm() < radius) pairs.push_back({i, j});
        }
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

// Direction in which candidate `cd` leaves its node at its start (or end), read at `reach`.
Vec3 leaving_direction(const Candidate& cd, bool at_start, double reach) {
  const Polyline line = at_start ? cd.polyline : reversed(cd.polyline);
  const Vec3 d = point_at_arc_length(line, reach) - line.front();
  return d.norm() > 0 ? Vec3(d.normalized()) : Vec3::Zero();
}

}  // namespace

std::vector<CandidateRow> crowded_knot_rows(const CurveNetwork& net, const std::vector<char>& chosen, double knot_size,
                                           const TriangleTree& tree) {
  const std::vector<Formation> f = formations(net);
  std::vector<int> formed;  // nodes this choice makes knots of
  for (size_t n = 0; n < net.nodes.size(); ++n) {
    double value = f[n].constant;
    for (const auto& [c, k] : f[n].terms) value += k * chosen[c];
    if (value >= 1) formed.push_back(static_cast<int>(n));
  }
  std::vector<Vec3> points;
  for (int n : formed) points.push_back(net.nodes[n].position);
  std::set<std::pair<std::vector<std::pair<int, double>>, double>> rows;
  const auto lifted = [&](const Vec3& p) { return Vec3(p + 0.5 * knot_size * outward_normal(tree, p, 2e-3)); };
  for (const auto& [a, b] : close_pairs(points, 2 * knot_size)) {
    const Formation &fi = f[formed[a]], &fj = f[formed[b]];
    if (fi.terms.empty() && fj.terms.empty()) continue;  // two loop crossings: no choice forms them
    if (tree.first_intersection(lifted(points[a]), lifted(points[b]))) continue;  // the object between them
    // Not both formed: f_i + f_j ≤ 1, the constants moved to the right. Two crossings: not all
    // of their curves at once (Σ ≤ |curves| − 1), the same on 0/1 choices but a tighter bound
    // for the program's relaxation where they share a curve.
    std::map<int, double> sum = fi.terms;
    for (const auto& [c, k] : fj.terms) sum[c] += k;
    double upper = 1 - fi.constant - fj.constant;
    if (fi.crossing && fj.crossing) {
      for (auto& [c, k] : sum) k = 1;
      upper = static_cast<double>(sum.size()) - 1;
    }
    rows.insert({{sum.begin(), sum.end()}, upper});
  }
  std::vector<CandidateRow> out;
  for (const auto& [terms, upper] : rows) out.push_back({terms, upper});
  return out;
}

OneSidedKnots one_sided_knots(const TriangleTree& tree, const std::vector<KeyLoop>& loops, const CurveNetwork& net,
                              double reach, double margin) {
  std::set<std::pair<int, int>> pairs;
  std::set<int> curves;
  for (const Crossing& x : net.crossings)
    if (x.angle < margin) pairs.insert({std::min(x.curve[0], x.curve[1]), std::max(x.curve[0], x.curve[1])});
  // Loop nodes: every candidate end there, with its side and leaving direction.
  struct EndAt {
    int candidate, side;
    Vec3 direction;
  };
  std::map<int, std::vector<EndAt>> ends;  // node → ends
  for (int c = 0; c < static_cast<int>(net.candidates.size()); ++c) {
    const Candidate& cd = net.candidates[c];
    ends[cd.start_node].push_back({c, cd.start_side, leaving_direction(cd, true, reach)});
    ends[cd.end_node].push_back({c, cd.end_side, leaving_direction(cd, false, reach)});
  }
  std::map<int, std::vector<double>> arcs;  // loop → arc lengths
  for (const auto& [node, at] : ends) {
    const Node& nd = net.nodes[node];
    const int l = nd.loop[0];
    if (nd.kind != NodeKind::kLoopNode) continue;
    if (!arcs.count(l)) arcs[l] = arc_lengths(loops[l].curve);
    const SurfaceCurve& loop = loops[l].curve;
    const double length = arcs[l].back();
    const auto along = [&](double s) { return point_at_arc(loop, arcs[l], std::fmod(s + 2 * length, length)); };
    const Vec3 forward = (along(nd.arc[0] + reach) - nd.position).normalized();
    const Vec3 back = (along(nd.arc[0] - reach) - nd.position).normalized();
    const Vec3 normal = outward_normal(tree, nd.position, 2e-3);
    // A curve leaving within the margin of the loop, either way, leaves a gap over π − margin
    // on its own side whatever the fourth rope does.
    std::vector<char> alone(at.size(), 0);
    for (size_t i = 0; i < at.size(); ++i) {
      alone[i] = largest_angular_gap({forward, back, at[i].direction, -at[i].direction}, normal) > M_PI - margin;
      if (alone[i]) curves.insert(at[i].candidate);
    }
    // The rest pair up on a loop with two open sides; only a kinked loop gives pairs here.
    if (net.ending_side[l] != 0) continue;
    for (size_t i = 0; i < at.size(); ++i)
      for (size_t j = 0; j < at.size(); ++j)
        if (!alone[i] && !alone[j] && at[i].side > 0 && at[j].side < 0 && at[i].candidate != at[j].candidate &&
            largest_angular_gap({forward, back, at[i].direction, at[j].direction}, normal) > M_PI - margin)
          pairs.insert({std::min(at[i].candidate, at[j].candidate), std::max(at[i].candidate, at[j].candidate)});
  }
  return {{curves.begin(), curves.end()}, {pairs.begin(), pairs.end()}};
}

}  // namespace ropenet::network_detail
