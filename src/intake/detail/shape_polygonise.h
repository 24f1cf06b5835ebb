// Marching tetrahedra on a regular grid: turns a signed distance function into a closed mesh.
// Private to src/intake/shapes.cpp (header-only so that the src/intake/*.cpp glob suffices).
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <unordered_map>
#include <utility>
#include <vector>

#include "ropenet/core/mesh.h"

namespace ropenet::intake_detail {

/// Negative inside, positive outside.
using ScalarField = std::function<double(const Vec3&)>;

/// Sample points of a regular grid and the field values there.
class FieldGrid {
 public:
  /// Covers `bounds` plus two cells on every side, so the surface never touches the grid border
  /// and the output is closed. The origin is shifted by an odd fraction of a cell so that planar
  /// faces of the object at round coordinates do not run through grid nodes.
  FieldGrid(const ScalarField& field, const Box3& bounds, double cell) : cell_(cell) {
    origin_ = bounds.min - Vec3::Constant(2.3183 * cell);
    for (int a = 0; a < 3; ++a)
      n_[a] = static_cast<int>(std::ceil((bounds.max[a] + 2 * cell - origin_[a]) / cell)) + 1;
    values_.resize(static_cast<std::size_t>(n_[0]) * n_[1] * n_[2]);
    for (int k = 0; k < n_[2]; ++k)
      for (int j = 0; j < n_[1]; ++j)
        for (int i = 0; i < n_[0]; ++i) {
          const double v = field(point(i, j, k));
          // A node exactly on the surface would make a zero-length edge crossing; count it as
          // outside instead (the surface moves by a negligible amount).
          values_[index(i, j, k)] = v == 0.0 ? 1e-12 : v;
        }
  }

  int size(int axis) const { return n_[axis]; }
  std::int64_t index(int i, int j, int k) const {
    return i + static_cast<std::int64_t>(n_[0]) * (j + static_cast<std::int64_t>(n_[1]) * k);
  }
  Vec3 point(int i, int j, int k) const { return origin_ + cell_ * Vec3(i, j, k); }
  double value(std::int64_t node) const { return values_[node]; }

 private:
  double cell_;
  Vec3 origin_;
  std::array<int, 3> n_{};
  std::vector<double> values_;
};

/// Builds the zero level set of a field sampled on a FieldGrid.
///
/// Every cube is split into the same six tetrahedra (Kuhn/Freudenthal: the paths from corner 000
/// to corner 111 along the axes in each of the 3! orders). The split is identical in every cube,
/// so neighbouring tetrahedra share their faces and the result is watertight and 2-manifold.
/// Corners are coded by bits (1 = +x, 2 = +y, 4 = +z); every tetrahedron edge joins a code to a
/// superset of it, which gives each grid edge a unique key (lower node, direction bits).
class TetPolygoniser {
 public:
  explicit TetPolygoniser(const FieldGrid& grid) : grid_(grid) {}

  TriMesh run() {
    for (int k = 0; k + 1 < grid_.size(2); ++k)
      for (int j = 0; j + 1 < grid_.size(1); ++j)
        for (int i = 0; i + 1 < grid_.size(0); ++i) polygonise_cube(i, j, k);
    TriMesh mesh;
    mesh.V.resize(static_cast<int>(points_.size()), 3);
    for (std::size_t v = 0; v < points_.size(); ++v) mesh.V.row(v) = points_[v].transpose();
    mesh.F.resize(static_cast<int>(faces_.size()), 3);
    for (std::size_t f = 0; f < faces_.size(); ++f)
      for (int c = 0; c < 3; ++c) mesh.F(f, c) = faces_[f][c];
    return mesh;
  }

 private:
  // Interpolation parameters stay this far from the grid nodes, which bounds every triangle's
  // shape away from degenerate.
  static constexpr double kMinT = 0.05;

  struct Corner {
    std::int64_t node;
    int code;
    Vec3 p;
    double value;
  };
  /// A surface vertex on the edge from an inside to an outside corner.
  struct EdgePoint {
    int id;
    Vec3 p, inside, outside;
  };

  void polygonise_cube(int i, int j, int k) {
    std::array<Corner, 8> c;
    int inside = 0;
    for (int code = 0; code < 8; ++code) {
      const int ci = i + (code & 1), cj = j + ((code >> 1) & 1), ck = k + ((code >> 2) & 1);
      c[code] = {grid_.index(ci, cj, ck), code, grid_.point(ci, cj, ck), 0.0};
      c[code].value = grid_.value(c[code].node);
      inside += c[code].value < 0;
    }
    if (inside == 0 || inside == 8) return;
    static constexpr int kAxisOrders[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2},
                                              {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    for (const auto& order : kAxisOrders) {
      const int a = 1 << order[0], b = a | (1 << order[1]);
      polygonise_tet({&c[0], &c[a], &c[b], &c[7]});
    }
  }

  void polygonise_tet(const std::array<const Corner*, 4>& t) {
    std::array<const Corner*, 4> in{}, out{};
    int n_in = 0, n_out = 0;
    for (const Corner* c : t) (c->value < 0 ? in[n_in++] : out[n_out++]) = c;
    if (n_in == 0 || n_out == 0) return;
    if (n_in == 1) {
      emit({edge_point(*in[0], *out[0]), edge_point(*in[0], *out[1]), edge_point(*in[0], *out[2])});
    } else if (n_out == 1) {
      emit({edge_point(*in[0], *out[0]), edge_point(*in[1], *out[0]), edge_point(*in[2], *out[0])});
    } else {
      // Quad ac, ad, bd, bc (a, b inside; c, d outside), split along its shorter diagonal.
      const EdgePoint ac = edge_point(*in[0], *out[0]), ad = edge_point(*in[0], *out[1]);
      const EdgePoint bc = edge_point(*in[1], *out[0]), bd = edge_point(*in[1], *out[1]);
      if ((ac.p - bd.p).squaredNorm() <= (ad.p - bc.p).squaredNorm()) {
        emit({ac, ad, bd});
        emit({ac, bd, bc});
      } else {
        emit({ad, bd, bc});
        emit({ad, bc, ac});
      }
    }
  }

  EdgePoint edge_point(const Corner& in, const Corner& out) {
    const Corner& lo = in.code < out.code ? in : out;
    const Corner& hi = in.code < out.code ? out : in;
    const std::int64_t key = lo.node * 8 + (lo.code ^ hi.code);
    auto [it, added] = edge_vertex_.try_emplace(key, static_cast<int>(points_.size()));
    if (added) {
      // Computed from (lo, hi) so the position does not depend on which tetrahedron asks first.
      const double t = std::clamp(lo.value / (lo.value - hi.value), kMinT, 1.0 - kMinT);
      points_.push_back(lo.p + t * (hi.p - lo.p));
    }
    return {it->second, points_[it->second], in.p, out.p};
  }

  /// Adds a triangle with its normal pointing from the inside corners to the outside corners. Each
  /// triangle vertex lies on an inside→outside edge that crosses the triangle's plane there, so
  /// all three edges agree on the side; summing them just guards against rounding.
  void emit(const std::array<EdgePoint, 3>& e) {
    const Vec3 n = (e[1].p - e[0].p).cross(e[2].p - e[0].p);
    double side = 0;
    for (const EdgePoint& q : e) side += n.dot(q.outside - q.inside);
    if (side >= 0)
      faces_.push_back({e[0].id, e[1].id, e[2].id});
    else
      faces_.push_back({e[0].id, e[2].id, e[1].id});
  }

  const FieldGrid& grid_;
  // Lookup only: vertex ids follow the deterministic creation order, never the map's order.
  std::unordered_map<std::int64_t, int> edge_vertex_;
  std::vector<Vec3> points_;
  std::vector<std::array<int, 3>> faces_;
};

/// The zero level set of `field` inside `bounds`, on a grid of the given cell size.
inline TriMesh polygonise_field(const ScalarField& field, const Box3& bounds, double cell) {
  const FieldGrid grid(field, bounds, cell);
  return TetPolygoniser(grid).run();
}

}  // namespace ropenet::intake_detail
