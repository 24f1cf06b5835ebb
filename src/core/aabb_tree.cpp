#include "ropenet/core/aabb_tree.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>

#include "ropenet/core/work_meter.h"

namespace ropenet {
namespace {
constexpr int kLeafSize = 8;
constexpr double kFourPi = 12.566370614359172;
}  // namespace

Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Voronoi-region walk (Ericson, Real-Time Collision Detection, §5.1.5).
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

double solid_angle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& p) {
  const Vec3 ra = a - p, rb = b - p, rc = c - p;
  const double la = ra.norm(), lb = rb.norm(), lc = rc.norm();
  const double num = ra.dot(rb.cross(rc));
  const double den = la * lb * lc + ra.dot(rb) * lc + rb.dot(rc) * la + rc.dot(ra) * lb;
  return 2.0 * std::atan2(num, den);
}

TriangleTree::TriangleTree(const TriMesh& mesh) : mesh_(mesh) {
  const int nf = mesh_.num_faces();
  order_.resize(nf);
  std::iota(order_.begin(), order_.end(), 0);
  std::vector<Vec3> centroids(nf);
  for (int f = 0; f < nf; ++f)
    centroids[f] = (mesh_.corner(f, 0) + mesh_.corner(f, 1) + mesh_.corner(f, 2)) / 3.0;
  nodes_.reserve(2 * std::max(1, nf / kLeafSize) + 2);
  build(0, nf, centroids);
  corners_.resize(nf);
  for (int i = 0; i < nf; ++i)
    for (int k = 0; k < 3; ++k) corners_[i][k] = mesh_.corner(order_[i], k);
  build_caps(0);
}

int TriangleTree::build(int first, int count, const std::vector<Vec3>& centroids) {
  const int id = static_cast<int>(nodes_.size());
  nodes_.push_back({});
  Box3 box, cbox;
  for (int i = first; i < first + count; ++i) {
    const int f = order_[i];
    for (int k = 0; k < 3; ++k) box.extend(mesh_.corner(f, k));
    cbox.extend(centroids[f]);
  }
  nodes_[id].box = box;
  nodes_[id].first = first;
  nodes_[id].count = count;
  if (count <= kLeafSize) return id;
  int axis = 0;
  cbox.extent().maxCoeff(&axis);
  const int mid = first + count / 2;
  std::nth_element(order_.begin() + first, order_.begin() + mid, order_.begin() + first + count,
                   [&](int x, int y) {
                     if (centroids[x][axis] != centroids[y][axis])
                       return centroids[x][axis] < centroids[y][axis];
                     return x < y;  // ties broken by index: the tree is deterministic
                   });
  const int left = build(first, mid - first, centroids);
  const int right = build(mid, first + count - mid, centroids);
  nodes_[id].left = left;
  nodes_[id].right = right;
  return id;
}

void TriangleTree::build_caps(int root) {
  // For every node, the chain boundary of its triangles: each directed edge counted +1, its
  // reverse −1; what is left over closes into loops. Computed bottom-up by merging children.
  std::vector<std::map<std::pair<int, int>, int>> chains(nodes_.size());
  std::vector<int> post;
  std::vector<int> stack = {root};
  while (!stack.empty()) {
    const int n = stack.back();
    stack.pop_back();
    post.push_back(n);
    if (nodes_[n].left >= 0) {
      stack.push_back(nodes_[n].left);
      stack.push_back(nodes_[n].right);
    }
  }
  auto add = [](std::map<std::pair<int, int>, int>& chain, int a, int b, int mult) {
    if (a < b) {
      if ((chain[{a, b}] += mult) == 0) chain.erase({a, b});
    } else {
      if ((chain[{b, a}] -= mult) == 0) chain.erase({b, a});
    }
  };
  for (auto it = post.rbegin(); it != post.rend(); ++it) {
    const int n = *it;
    Node& node = nodes_[n];
    auto& chain = chains[n];
    if (node.left < 0) {
      for (int i = node.first; i < node.first + node.count; ++i) {
        const int f = order_[i];
        for (int k = 0; k < 3; ++k) add(chain, mesh_.F(f, k), mesh_.F(f, (k + 1) % 3), 1);
      }
    } else {
      chain = std::move(chains[node.left]);
      for (const auto& [edge, mult] : chains[node.right]) add(chain, edge.first, edge.second, mult);
      chains[node.right].clear();
    }
    node.cap_first = static_cast<int>(caps_.size());
    Vec3 center = Vec3::Zero();
    int vertices = 0;
    for (const auto& [edge, mult] : chain) {
      for (int m = 0; m < std::abs(mult); ++m)
        caps_.push_back(mult > 0 ? std::array<int, 2>{edge.first, edge.second}
                                 : std::array<int, 2>{edge.second, edge.first});
      center += mesh_.vertex(edge.first) + mesh_.vertex(edge.second);
      vertices += 2;
    }
    node.cap_count = static_cast<int>(caps_.size()) - node.cap_first;
    node.cap_center = vertices > 0 ? Vec3(center / vertices) : node.box.center();
    if (node.left >= 0) {
      // Children's chains are no longer needed once merged.
      chains[node.left].clear();
    }
  }
}

double TriangleTree::winding_rec(int n, const Vec3& p) const {
  const Node& node = nodes_[n];
  if (!node.box.contains(p) && node.cap_count < node.count) {
    // p is outside the convex hull of the subtree and of its closing fan: the closed chain
    // (triangles ∪ fan) has winding number 0 at p, so the triangles' share equals minus the
    // fan's, i.e. the sum over boundary edges (a, b) of the solid angle of (a, b, apex).
    double sum = 0;
    for (int i = node.cap_first; i < node.cap_first + node.cap_count; ++i)
      sum += solid_angle(mesh_.vertex(caps_[i][0]), mesh_.vertex(caps_[i][1]), node.cap_center, p);
    return sum;
  }
  if (node.left < 0) {
    double sum = 0;
    for (int i = node.first; i < node.first + node.count; ++i) {
      const std::array<Vec3, 3>& t = corners_[i];
      sum += solid_angle(t[0], t[1], t[2], p);
    }
    return sum;
  }
  return winding_rec(node.left, p) + winding_rec(node.right, p);
}

double TriangleTree::winding_number(const Vec3& p) const {
  count_surface_query();
  if (mesh_.num_faces() == 0) return 0;
  return winding_rec(0, p) / kFourPi;
}

void TriangleTree::closest_rec(int n, const Vec3& p, Closest& best, int& slot) const {
  const Node& node = nodes_[n];
  if (node.left < 0) {
    for (int i = node.first; i < node.first + node.count; ++i) {
      const int f = order_[i];
      const std::array<Vec3, 3>& t = corners_[i];
      const Vec3 q = closest_point_on_triangle(p, t[0], t[1], t[2]);
      const double d2 = (q - p).squaredNorm();
      if (d2 < best.squared_distance || (d2 == best.squared_distance && f < best.face)) {
        best = {f, q, d2};
        slot = i;
      }
    }
    return;
  }
  const double dl = nodes_[node.left].box.squared_distance(p);
  const double dr = nodes_[node.right].box.squared_distance(p);
  const int first = dl <= dr ? node.left : node.right;
  const int second = dl <= dr ? node.right : node.left;
  if (std::min(dl, dr) <= best.squared_distance) closest_rec(first, p, best, slot);
  if (std::max(dl, dr) <= best.squared_distance) closest_rec(second, p, best, slot);
}

namespace {
// The face this thread found last, and in which tree.
struct LastFound {
  const TriangleTree* tree = nullptr;
  int slot = -1;
};
thread_local LastFound last_found;
}  // namespace

TriangleTree::Closest TriangleTree::closest_point(const Vec3& p) const {
  count_surface_query();
  Closest best;
  best.squared_distance = INFINITY;
  if (mesh_.num_faces() == 0) return best;
  // The face found last on this thread bounds the search from the start: rope points are asked
  // for one after another along a rope, so it is near, and far fewer boxes are opened. It only
  // bounds: every face at or under the bound is still visited, so the answer is the one found
  // without it (the nearest face; of equally near ones the lowest-numbered).
  int slot = -1;
  if (last_found.tree == this && last_found.slot >= 0 && last_found.slot < static_cast<int>(corners_.size())) {
    slot = last_found.slot;
    const std::array<Vec3, 3>& t = corners_[slot];
    const Vec3 q = closest_point_on_triangle(p, t[0], t[1], t[2]);
    best = {order_[slot], q, (q - p).squaredNorm()};
  }
  closest_rec(0, p, best, slot);
  last_found = {this, slot};
  return best;
}

void TriangleTree::within_rec(int n, const Vec3& p, double r2, std::vector<int>& out) const {
  const Node& node = nodes_[n];
  if (node.box.squared_distance(p) > r2) return;
  if (node.left < 0) {
    for (int i = node.first; i < node.first + node.count; ++i) {
      const std::array<Vec3, 3>& t = corners_[i];
      const Vec3 q = closest_point_on_triangle(p, t[0], t[1], t[2]);
      if ((q - p).squaredNorm() <= r2) out.push_back(order_[i]);
    }
    return;
  }
  within_rec(node.left, p, r2, out);
  within_rec(node.right, p, r2, out);
}

std::vector<int> TriangleTree::faces_within(const Vec3& p, double radius) const {
  count_surface_query();
  std::vector<int> out;
  if (mesh_.num_faces() > 0) within_rec(0, p, radius * radius, out);
  std::sort(out.begin(), out.end());
  return out;
}

double TriangleTree::distance(const Vec3& p) const {
  return std::sqrt(closest_point(p).squared_distance);
}

namespace {
// Segment p + t·d, t ∈ [0, 1], against a box (slab test).
bool segment_hits_box(const Vec3& p, const Vec3& d, const Box3& box) {
  double t0 = 0, t1 = 1;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-300) {
      if (p[i] < box.min[i] || p[i] > box.max[i]) return false;
      continue;
    }
    double a = (box.min[i] - p[i]) / d[i], b = (box.max[i] - p[i]) / d[i];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return false;
  }
  return true;
}

// Möller–Trumbore; returns t in [0, 1] or a negative value.
double segment_triangle(const Vec3& p, const Vec3& d, const Vec3& a, const Vec3& b,
                        const Vec3& c) {
  const Vec3 e1 = b - a, e2 = c - a;
  const Vec3 h = d.cross(e2);
  const double det = e1.dot(h);
  if (std::abs(det) < 1e-300) return -1;
  const double inv = 1.0 / det;
  const Vec3 s = p - a;
  const double u = inv * s.dot(h);
  if (u < 0 || u > 1) return -1;
  const Vec3 q = s.cross(e1);
  const double v = inv * d.dot(q);
  if (v < 0 || u + v > 1) return -1;
  const double t = inv * e2.dot(q);
  return (t >= 0 && t <= 1) ? t : -1;
}
}  // namespace

std::optional<TriangleTree::Hit> TriangleTree::first_intersection(const Vec3& a,
                                                                  const Vec3& b) const {
  count_surface_query();
  if (mesh_.num_faces() == 0) return std::nullopt;
  const Vec3 d = b - a;
  std::optional<Hit> best;
  std::vector<int> stack = {0};
  while (!stack.empty()) {
    const int n = stack.back();
    stack.pop_back();
    const Node& node = nodes_[n];
    if (!segment_hits_box(a, d, node.box)) continue;
    if (node.left >= 0) {
      stack.push_back(node.left);
      stack.push_back(node.right);
      continue;
    }
    for (int i = node.first; i < node.first + node.count; ++i) {
      const int f = order_[i];
      const std::array<Vec3, 3>& c = corners_[i];
      const double t = segment_triangle(a, d, c[0], c[1], c[2]);
      if (t >= 0 && (!best || t < best->t || (t == best->t && f < best->face))) best = Hit{f, t};
    }
  }
  return best;
}

bool TriangleTree::segment_meets_surface(const Vec3& a, const Vec3& b) const {
  count_surface_query();
  if (mesh_.num_faces() == 0) return false;
  const Vec3 d = b - a;
  // Depth-first with a stack on the frame: the tree is balanced, so its depth is about
  // log2(faces / leaf size), far under the room here.
  constexpr int kRoom = 128;
  int stack[kRoom];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (!segment_hits_box(a, d, node.box)) continue;
    if (node.left >= 0) {
      if (top + 2 > kRoom) return first_intersection(a, b).has_value();  // never on a balanced tree
      stack[top++] = node.left;
      stack[top++] = node.right;
      continue;
    }
    for (int i = node.first; i < node.first + node.count; ++i) {
      const std::array<Vec3, 3>& c = corners_[i];
      if (segment_triangle(a, d, c[0], c[1], c[2]) >= 0) return true;
    }
  }
  return false;
}

namespace {
// Between two surface points, adds surface points until the chord between neighbours stays
// within `tol` of the surface (a chord across a crease otherwise cuts the corner).
void refine_on_surface(const TriangleTree& tree, const Vec3& a, const Vec3& b, double tol, int depth,
                       Polyline& out) {
  const Vec3 m = 0.5 * (a + b);
  const Vec3 q = tree.closest_point(m).point;
  if (depth > 0 && (q - m).norm() > tol) {
    refine_on_surface(tree, a, q, tol, depth - 1, out);
    out.push_back(q);
    refine_on_surface(tree, q, b, tol, depth - 1, out);
  }
}
}  // namespace

Polyline lay_on_surface(const TriangleTree& tree, const Polyline& line, double step) {
  if (line.size() < 2) return line;
  const double tol = step / 50;
  Polyline out = {line.front()};
  for (size_t i = 1; i < line.size(); ++i) {
    const Vec3 a = line[i - 1], b = line[i];
    const int pieces = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
    Vec3 prev = a;
    for (int k = 1; k <= pieces; ++k) {
      const Vec3 next = k == pieces ? b : tree.closest_point(a + (b - a) * (double(k) / pieces)).point;
      refine_on_surface(tree, prev, next, tol, 10, out);
      out.push_back(next);
      prev = next;
    }
  }
  return out;
}

}  // namespace ropenet
