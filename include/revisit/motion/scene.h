// revisit::motion::Scene — a Problem prepared for leg computations (DESIGN.md §2.5–§2.6):
// the landmarks indexed (the targets last), the working domain, the rays' reach, the
// obstacles and the start as exact sets; and, each in its own class, the exact per-landmark
// sets (SetCache) and the double-precision bounds that prefilter work (Bounds).
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "revisit/core/box.h"
#include "revisit/core/kernel.h"
#include "revisit/core/map.h"
#include "revisit/motion/backprojection.h"
#include "revisit/motion/bounds.h"
#include "revisit/motion/problem.h"
#include "revisit/motion/set_cache.h"

namespace revisit::motion {

/// One Scene per thread: its CGAL sets (the obstacles, the start, every cached set) must never
/// be read by two threads at once (CGAL's overlays write into their operands), so the planner
/// gives each worker its own Scene of the same Problem (Scene::worker_of), which share only the
/// point landmarks' prototypes (PrototypeSets guards them).
class Scene {
 public:
  explicit Scene(const Problem& problem);
  /// A Scene of `sibling`'s Problem for another worker thread: sets of its own, but the point
  /// landmarks' prototypes shared with `sibling` (built once for all workers).
  static std::unique_ptr<Scene> worker_of(const Scene& sibling);
  ~Scene();
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  const Problem& problem() const { return problem_; }
  const Map& map() const { return problem_.map(); }
  const HeadingGrid& grid() const { return problem_.grid(); }
  double tol_m() const { return problem_.tol_m(); }
  /// How far inside its exact set every guarantee is read (core/certainty.h): the sonar's
  /// apex is kept that far away, forbidden shadows and obstacles are dilated by it,
  /// departure sets eroded by it, and the start set must lie that far inside BACKF.
  double margin_m() const { return problem_.margin_m(); }
  /// Rays: twice the domain diameter, or the map's max_leg_length_m (bounded).
  const Reach& reach() const { return reach_; }
  /// Working domain D: bounding box of the map enlarged by 1.1·range_max (xmin, ymin, xmax, ymax).
  const Box& domain() const { return domain_; }

  /// Landmarks then the targets (in the map's order): count, access, lookup (throws Error for
  /// an unknown id).
  int landmark_count() const { return static_cast<int>(landmarks_.size()); }
  const Landmark& landmark(int i) const { return landmarks_[i]; }
  int index_of(const std::string& id) const;
  /// Index of the map's target t (0: the target, or a tour's first target in map order).
  int target_index(int t = 0) const { return static_cast<int>(map().landmarks.size()) + t; }
  int target_count() const { return static_cast<int>(map().targets.size()); }
  bool is_target(int i) const { return i >= target_index(); }

  /// The obstacles (exact, as given: their own outer set).
  const OuterSet& obstacles() const { return obstacles_; }
  /// The start set, outer side (the uncertainty disk's outer polygon, or the polygon).
  const OuterSet& start_outer() const { return start_outer_; }
  /// The start set (or point) dilated by the square of half-side margin_m: what must lie in
  /// BACKF for a leg from the start.
  const OuterSet& start_guard() const { return start_guard_; }
  /// True if the start is a single point (then start_point() is it).
  bool start_is_point() const;
  Point start_point() const;
  /// A box around the start set and the start point (xmin, ymin, xmax, ymax).
  const Box& start_box() const { return start_box_; }

  /// The exact per-landmark sets (slices, A2D, BACK, front regions, departure sets).
  const SetCache& sets() const { return *sets_; }
  /// Double-precision supersets of them, for quick rejections.
  const Bounds& bounds() const { return *bounds_; }

 private:
  Scene(const Problem& problem, std::shared_ptr<const PrototypeSets> prototypes);
  Problem problem_;
  Reach reach_;
  Box domain_{};
  std::vector<Landmark> landmarks_;
  OuterSet obstacles_;
  OuterSet start_outer_;
  OuterSet start_guard_;
  Box start_box_{};
  std::unique_ptr<SetCache> sets_;
  std::unique_ptr<Bounds> bounds_;
};

}  // namespace revisit::motion
