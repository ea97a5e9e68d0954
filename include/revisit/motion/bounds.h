// revisit::motion::Bounds — double-precision supersets of a Scene's exact sets (boxes and
// convex hulls), and the prefilters built on them: they reject legs, headings and forbidden
// landmarks before any exact work. Every bound errs outward by a stated slack, so a rejection
// is certain (up to slivers of ~1e-9 m², whose loss costs completeness, never soundness); no
// guarantee is ever read from them.
#pragma once

#include <array>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <tuple>
#include <utility>
#include <vector>

#include "revisit/core/box.h"
#include "revisit/core/plain_polygon.h"
#include "revisit/motion/set_cache.h"

namespace revisit::motion {

class Scene;
struct LegQuery;

class Bounds {
 public:
  /// The bounds of `scene`'s sets; `scene` outlives them (they are the Scene's own).
  explicit Bounds(const Scene& scene);
  ~Bounds();
  Bounds(const Bounds&) = delete;
  Bounds& operator=(const Bounds&) = delete;

  /// A box around A2D_out of landmark i (so around every slice of it): the landmark's box
  /// grown by its detection reach, computed without CGAL.
  const Box& reach_box(int i) const { return reach_boxes_[i]; }
  /// Where a launch point whose first leg goes to landmark i is looked for: its reach box
  /// grown by range_max_m (so the first leg detects it within about two sonar ranges), within
  /// the domain.
  Box launch_box(int i) const;
  /// The landmarks that may be met first on a leg from `from` (nothing: the start, or a
  /// launch box) to `to` whose trajectories lie in `leg_box`: every other landmark whose reach
  /// box meets it (cached per (from, to, leg_box)).
  const std::vector<int>& leg_forbidden(std::optional<int> from, int to, const Box& leg_box) const;
  /// Convex hull of landmark i's inner slice over a span of headings (cached).
  const std::vector<Vec2>& slice_hull(int i, const CellSpan& span) const;
  const std::vector<Vec2>& slice_hull(int i, long k) const { return slice_hull(i, CellSpan{k, 1}); }
  /// A convex superset of landmark i's outer slice over a span of headings (cached).
  const std::vector<Vec2>& outer_slice_hull(int i, const CellSpan& span) const;
  const std::vector<Vec2>& outer_slice_hull(int i, long k) const {
    return outer_slice_hull(i, CellSpan{k, 1});
  }
  /// A convex superset of goal_back(i, c), from the slice's hull alone (cached).
  const std::vector<Vec2>& goal_back_hull(int i, const CourseCell& c) const;
  /// A convex superset of departure(i, k, method) (cached).
  const std::vector<Vec2>& departure_hull(int i, long k, DepartureMethod method) const;
  /// A convex superset of P_in ⊕ (−C ⊕ [−m, m]²) ⊇ front_region(to, c), P_in over c's sensor
  /// span and C the cone of c's courses.
  std::vector<Vec2> goal_wback_hull(int to, const CourseCell& c) const;
  /// A convex superset of O ⊕ (−C ⊕ [−m, m]²), O landmark i's outer slice over c's sensor
  /// span and C the cone of c's courses: of every shadow (weak_backprojection) of a part of O
  /// (cached).
  const std::vector<Vec2>& shadow_hull(int i, const CourseCell& c) const;
  /// A convex polygon inside every start that may see landmark i at t = 0 with a heading of
  /// the span, so inside seen_at_start(i, span) — by a centimetre radially and 1e-4 rad across,
  /// far more than the doubles' rounding: the sonar's footprint at the span's middle heading,
  /// reversed and placed on a point of the landmark, less its inner arc. Empty for a beam of
  /// 180° or more (cached).
  const std::vector<Vec2>& seen_core(int i, const CellSpan& span) const;
  const std::vector<Vec2>& seen_core(int i, long k) const { return seen_core(i, CellSpan{k, 1}); }

 private:
  const Scene& scene_;
  std::vector<Box> reach_boxes_;

  std::vector<Vec2> wback_hull_of(const std::vector<Vec2>& hull,
                                  const registration::HeadingCell& courses) const;
  template <class Key, class Value, class Compute>
  const Value& cached(std::map<Key, std::unique_ptr<Value>>& cache, const Key& key, Compute compute) const;
  // Sets of a span are keyed by the course cell {span.first, span}, reduced.
  using CellKey = std::pair<int, CourseCell>;
  mutable std::mutex mutex_;
  using LegKey = std::tuple<std::optional<int>, int, std::array<double, 4>>;  // from, to, leg box
  mutable std::map<LegKey, std::unique_ptr<std::vector<int>>> leg_forbidden_;
  mutable std::map<CellKey, std::unique_ptr<std::vector<Vec2>>> slice_hulls_;
  mutable std::map<CellKey, std::unique_ptr<std::vector<Vec2>>> back_hulls_;
  mutable std::map<CellKey, std::unique_ptr<std::vector<Vec2>>> outer_slice_hulls_;
  mutable std::map<CellKey, std::unique_ptr<std::vector<Vec2>>> shadow_hulls_;
  mutable std::map<CellKey, std::unique_ptr<std::vector<Vec2>>> seen_cores_;
  // Keyed by (landmark, cell) for method 1 and (landmark, −1) for method 2.
  mutable std::map<std::pair<int, long>, std::unique_ptr<std::vector<Vec2>>> departure_hulls_;
};

/// Cheap necessary condition for a link at the commanded heading of `cell`: the whole cone
/// [θd − α, θd + α] points from a disk enclosing `from`'s A2D_out (or the start) towards a
/// disk enclosing `to`'s A2D_out. False means the link certainly does not exist.
bool heading_may_link(const Scene& scene, std::optional<int> from, int to, long cell);

/// An upper bound of area(D) from convex hulls, no exact work: 0 means the link certainly
/// does not exist at this heading. For a leg from the start, the area of the start region
/// that may lie in BACKF.
double link_area_bound(const Scene& scene, const LegQuery& query);

/// An upper bound of the radius of any disk inside D, from the same convex hull H ⊇ D, no
/// exact work: a disk of radius r inside the convex H has every edge line at least r from its
/// centre, so area(H) ≥ r·perimeter(H)/2, and r ≤ 2·area(H)/perimeter(H) (inflated by 1e-6
/// for the doubles' rounding). 0 means the link certainly does not exist at this heading.
double link_radius_bound(const Scene& scene, const LegQuery& query);

/// link_area_bound less the largest part of its convex superset of D that one of the
/// `forbidden` landmarks' seen_core covers over one cell of the cone: a start there may see
/// that landmark first, so no point of D lies in it. Tighter where the beam is wide and the
/// landmarks close; it only rejects (the candidates stay ranked by link_area_bound).
double link_area_bound_less_starts(const Scene& scene, const LegQuery& query,
                                   const std::vector<int>& forbidden);

}  // namespace revisit::motion
