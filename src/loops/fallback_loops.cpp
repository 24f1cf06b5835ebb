// Loops of our own where the segmentation leaves the object free (paper Fig. 33a fails here).
// Rule (docs/method/loops.md, "Fallback loops"):
//   R1 no key loop at all → cross-sections around the three principal axes: at each waist
//      (a section clearly shorter than the longest ones on both sides) or else through the
//      centroid;
//   R2 a part (the surface cut along all loops) with a handle → the shortest plane section
//      inside that part that does not cut it in two (a loop around the handle), repeated;
//   R3 a part bounded by one loop and holding more than half the surface → sections through
//      that part's centroid around its principal axes, where they fit inside it;
//   R4 a branch no loop ties — a piece a plane section cuts off, under 35% of the surface and
//      reaching out further from the cut than the section is wide (a leg, an arm, a spout; not
//      a bump) — gets the loop at its root (the section cutting off the most of it).
#include <algorithm>
#include <optional>
#include <cmath>
#include <sstream>

#include "loops/detail/loop_builders.h"
#include "ropenet/core/face_regions.h"

namespace ropenet::loops_detail {
namespace {

struct Candidate {
  SurfaceCurve curve;
  double length = 0;
};

std::vector<const SurfaceCurve*> curves_of(const std::vector<KeyLoop>& loops) {
  std::vector<const SurfaceCurve*> out;
  for (const KeyLoop& l : loops) out.push_back(&l.curve);
  return out;
}

std::string fmt(double x) {
  std::ostringstream s;
  s.precision(3);
  s << x;
  return s.str();
}

// Range of the mesh's vertices projected on `axis`.
std::pair<double, double> extent_along(const TriMesh& mesh, const Vec3& axis) {
  double lo = INFINITY, hi = -INFINITY;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const double h = axis.dot(mesh.vertex(v));
    lo = std::min(lo, h);
    hi = std::max(hi, h);
  }
  return {lo, hi};
}

double offset_at(const std::pair<double, double>& range, int j, int n) {
  return range.first + (range.second - range.first) * (j + 0.5) / n;
}

// Waists along an axis: valleys of the section-length profile, each clearly shorter (by
// `ratio`) than the longest section on either side. Returns the valley middles' indices.
std::vector<int> waists(const std::vector<double>& length, double ratio) {
  const int n = static_cast<int>(length.size());
  std::vector<int> out;
  int j = 1;
  while (j < n - 1) {
    if (!(length[j] <= length[j - 1])) {
      ++j;
      continue;
    }
    int end = j;  // a plateau of equal-ish values counts as one valley
    while (end + 1 < n && length[end + 1] <= length[j] * 1.01 && length[end + 1] >= length[j] * 0.99) ++end;
    if (end + 1 < n && length[end + 1] > length[end]) {
      const double low = *std::min_element(length.begin() + j, length.begin() + end + 1);
      const double left = *std::max_element(length.begin(), length.begin() + j);
      const double right = *std::max_element(length.begin() + end + 1, length.end());
      if (low > 0 && low <= ratio * std::min(left, right)) out.push_back((j + end) / 2);
    }
    j = end + 1;
  }
  return out;
}

// Share of the curve's segments lying in faces of region `which`.
double share_in_region(const SurfaceCurve& c, const FaceRegions& regions, int which) {
  int inside = 0;
  for (int f : c.faces) inside += regions.label[f] == which;
  return c.faces.empty() ? 0.0 : double(inside) / c.faces.size();
}


class Fallback {
 public:
  Fallback(const TriMesh& mesh, const MeshAdjacency& adj, const KeyLoopsOptions& options,
           std::vector<KeyLoop>& loops, std::vector<std::string>& notes)
      : mesh_(mesh), adj_(adj), opt_(options), loops_(loops), notes_(notes) {
    std::vector<int> all(mesh.num_faces());
    for (int f = 0; f < mesh.num_faces(); ++f) all[f] = f;
    principal_axes(mesh, all, centroid_, axes_);
  }

  void run() {
    if (opt_.fallback.principal_sections_only) {
      add_principal_sections();
      return;
    }
    if (loops_.empty()) add_principal_sections();
    add_branch_loops();
    for (int round = 0; round < opt_.fallback.max_rounds; ++round)
      if (!fix_one_free_part()) break;
  }

 private:
  void add(SurfaceCurve curve) {
    loops_.push_back(make_key_loop(mesh_, adj_, std::move(curve), LoopSource::kFallback));
  }

  // R1: the object has no key loop at all.
  void add_principal_sections() {
    const int n = opt_.fallback.sections_per_axis;
    int added = 0;
    for (int i = 0; i < 3; ++i) {
      const Vec3 axis = axes_.col(i);
      const auto range = extent_along(mesh_, axis);
      std::vector<double> profile(n);
      // The girth: a rope round the whole section (its hull in the plane). The sections' total
      // length would count the walls of every hole a plane passes through, and a perforated part
      // would show a waist at every row of holes.
      for (int j = 0; j < n; ++j) {
        const double offset = offset_at(range, j, n);
        profile[j] = polyline_length(hull_in_plane(plane_sections(mesh_, adj_, axis, offset), offset * axis, axis));
      }
      std::vector<double> offsets;
      if (!opt_.fallback.principal_sections_only)
        for (int j : waists(profile, opt_.fallback.waist_ratio)) offsets.push_back(offset_at(range, j, n));
      if (offsets.empty()) offsets.push_back(axis.dot(centroid_));
      for (double offset : offsets)
        for (SurfaceCurve& c : plane_sections(mesh_, adj_, axis, offset))
          if (c.length() >= opt_.min_length) {
            add(std::move(c));
            ++added;
          }
    }
    notes_.push_back(std::string(opt_.fallback.principal_sections_only ? "" : "the segmentation gave no key loop: ") +
                     "added " + std::to_string(added) +
                     " cross-sections around the principal axes (at waists, else through the centroid)");
  }

  struct Branch {
    SurfaceCurve curve;
    std::vector<char> side;  // faces cut off by the curve
    double area_fraction = 0;
  };

  // The faces of the smaller piece the curve cuts off, or nothing if it does not separate.
  std::optional<std::pair<std::vector<char>, double>> small_side(const SurfaceCurve& c) const {
    const FaceRegions parts = face_regions(mesh_, adj_, cut_edges(mesh_, {&c}));
    if (parts.count != 2) return std::nullopt;
    double area[2] = {0, 0};
    for (int f = 0; f < mesh_.num_faces(); ++f) area[parts.label[f]] += face_area(mesh_, f);
    const int small = area[0] <= area[1] ? 0 : 1;
    std::vector<char> side(mesh_.num_faces());
    for (int f = 0; f < mesh_.num_faces(); ++f) side[f] = parts.label[f] == small;
    return std::make_pair(std::move(side), area[small] / (area[0] + area[1]));
  }

  static double overlap(const std::vector<char>& a, const std::vector<char>& b) {
    int both = 0, na = 0, nb = 0;
    for (size_t f = 0; f < a.size(); ++f) {
      both += a[f] && b[f];
      na += a[f];
      nb += b[f];
    }
    return std::min(na, nb) > 0 ? double(both) / std::min(na, nb) : 0.0;
  }

  // R4: branches that no loop ties get a loop at their root.
  void add_branch_loops() {
    const std::vector<const SurfaceCurve*> existing = curves_of(loops_);
    const CurveFaceIndex index(mesh_, adj_, existing);
    std::vector<std::vector<char>> tied;  // pieces already cut off by a key loop
    for (const KeyLoop& l : loops_)
      if (auto side = small_side(l.curve)) tied.push_back(std::move(side->first));
    const int n = opt_.fallback.sections_per_axis;
    std::vector<Branch> branches;
    for (int i = 0; i < 3; ++i) {
      const Vec3 axis = axes_.col(i);
      const auto range = extent_along(mesh_, axis);
      for (int j = 0; j < n; ++j) {
        const double offset = offset_at(range, j, n);
        for (SurfaceCurve& c : plane_sections(mesh_, adj_, axis, offset)) {
          if (c.length() < opt_.min_length || curve_crosses_any(mesh_, adj_, c, index, existing)) continue;
          auto side = small_side(c);
          if (!side || side->second > 0.35) continue;
          double reach = 0;
          for (int f = 0; f < mesh_.num_faces(); ++f)
            if (side->first[f])
              for (int k = 0; k < 3; ++k) reach = std::max(reach, std::abs(axis.dot(mesh_.corner(f, k)) - offset));
          if (reach < c.length() / M_PI) continue;  // a bump, not a branch
          const bool already = std::any_of(tied.begin(), tied.end(), [&](const std::vector<char>& t) {
            int in = 0, total = 0;
            for (size_t f = 0; f < t.size(); ++f) {
              total += side->first[f];
              in += side->first[f] && t[f];
            }
            return total > 0 && in >= 0.9 * total;
          });
          if (already) continue;
          branches.push_back({std::move(c), std::move(side->first), side->second});
        }
      }
    }
    // Roots first: of the sections cutting off the same branch, the one cutting off most.
    std::stable_sort(branches.begin(), branches.end(), [](const Branch& a, const Branch& b) {
      return a.area_fraction > b.area_fraction;
    });
    std::vector<const Branch*> chosen;
    for (const Branch& b : branches) {
      const bool same_branch = std::any_of(chosen.begin(), chosen.end(), [&](const Branch* c) {
        return overlap(b.side, c->side) > 0.5 || !curve_crossings(mesh_, adj_, b.curve, c->curve).empty();
      });
      if (!same_branch) chosen.push_back(&b);
    }
    for (const Branch* b : chosen) add(b->curve);
    if (!chosen.empty())
      notes_.push_back(std::to_string(chosen.size()) +
                       " branch(es) without a loop: added a loop at the root of each");
  }

  // Finds one free part and adds loops to it; false when every part is held.
  bool fix_one_free_part() {
    const auto cut = cut_edges(mesh_, curves_of(loops_));
    const FaceRegions regions = face_regions(mesh_, adj_, cut);
    for (int r = 0; r < regions.count; ++r) {
      const RegionShape shape = region_shape(mesh_, adj_, regions.label, r, cut);
      if (shape.genus > 0) {
        if (add_handle_loop(regions, r, shape)) return true;
      } else if (shape.borders <= 1 && shape.area_fraction > opt_.fallback.cap_area_fraction) {
        if (add_sections_in_cap(regions, r, shape)) return true;
      }
    }
    return false;
  }

  // R2: the shortest candidate inside region r that leaves it in one piece.
  bool add_handle_loop(const FaceRegions& regions, int r, const RegionShape& shape) {
    const int n = opt_.fallback.sections_per_axis;
    const std::vector<const SurfaceCurve*> existing = curves_of(loops_);
    const CurveFaceIndex index(mesh_, adj_, existing);
    std::optional<SurfaceCurve> best;
    for (int i = 0; i < 3; ++i) {
      const Vec3 axis = axes_.col(i);
      const auto range = extent_along(mesh_, axis);
      for (int j = 0; j < n; ++j)
        for (SurfaceCurve& c : plane_sections(mesh_, adj_, axis, offset_at(range, j, n))) {
          const double len = c.length();
          if (len < opt_.min_length || (best && len >= best->length())) continue;
          if (share_in_region(c, regions, r) < 0.999 ||
              curve_crosses_any(mesh_, adj_, c, index, existing))
            continue;
          std::vector<const SurfaceCurve*> cut = curves_of(loops_);
          cut.push_back(&c);
          if (face_regions(mesh_, adj_, cut_edges(mesh_, cut)).count != regions.count) continue;
          best = std::move(c);
        }
    }
    if (!best) {
      notes_.push_back("a part of genus " + std::to_string(shape.genus) +
                       " has no plane section around its handle; left as it is");
      return false;
    }
    notes_.push_back("a part of genus " + std::to_string(shape.genus) +
                     ": added a loop around a handle (length " + fmt(best->length()) + ")");
    add(std::move(*best));
    return true;
  }

  // R3: sections through the centroid of a large cap, around its principal axes.
  bool add_sections_in_cap(const FaceRegions& regions, int r, const RegionShape& shape) {
    int added = 0;
    std::vector<KeyLoop> fresh;
    const std::vector<const SurfaceCurve*> existing = curves_of(loops_);
    const CurveFaceIndex index(mesh_, adj_, existing);
    for (int i = 0; i < 3; ++i) {
      for (SurfaceCurve& c : plane_sections(mesh_, adj_, shape.axes.col(i), shape.axes.col(i).dot(shape.centroid))) {
        if (c.length() < opt_.min_length || share_in_region(c, regions, r) < 0.999) continue;
        if (curve_crosses_any(mesh_, adj_, c, index, existing)) continue;
        fresh.push_back(make_key_loop(mesh_, adj_, std::move(c), LoopSource::kFallback));
        ++added;
      }
    }
    if (added == 0) {
      notes_.push_back("a part holding " + fmt(100 * shape.area_fraction) +
                       "% of the surface behind one loop: no cross-section fits inside it");
      return false;
    }
    for (KeyLoop& l : fresh) loops_.push_back(std::move(l));
    notes_.push_back("a part holding " + fmt(100 * shape.area_fraction) +
                     "% of the surface behind one loop: added " + std::to_string(added) +
                     " cross-sections through its centroid");
    return true;
  }

  const TriMesh& mesh_;
  const MeshAdjacency& adj_;
  const KeyLoopsOptions& opt_;
  std::vector<KeyLoop>& loops_;
  std::vector<std::string>& notes_;
  Vec3 centroid_;
  Eigen::Matrix3d axes_;
};

}  // namespace

void add_fallback_loops(const TriMesh& mesh, const MeshAdjacency& adj, const KeyLoopsOptions& options,
                        std::vector<KeyLoop>& loops, std::vector<std::string>& notes) {
  Fallback(mesh, adj, options, loops, notes).run();
}

}  // namespace ropenet::loops_detail
