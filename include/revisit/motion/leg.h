// One leg of a plan (DESIGN.md §2.5–§2.6, paper §IV-C, IV-D-1): from a departure landmark
// (or the start) at a commanded heading, every trajectory is certain to detect the goal
// landmark before any other. BACKF = ⋂_j G_j over the cells of the heading cone, departure
// sets for both methods, and the link set D = Dep ∩ BACKF.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "revisit/core/certainty.h"
#include "revisit/core/kernel.h"
#include "revisit/core/map.h"
#include "revisit/motion/backprojection.h"
#include "revisit/motion/headings.h"

namespace revisit::motion {

/// How the vehicle leaves a landmark (paper §IV-D-1).
enum class DepartureMethod {
  SeeWhileLeaving = 1,  ///< method 1: leave at the commanded heading while seeing it
  TurnOnTheSpot = 2,    ///< method 2: see it (range only), turn on the spot, leave
};

/// The map prepared for leg computations: landmark indices (the target is the last one),
/// the working domain, and caches of registration slices and projections. Thread-safe:
/// every const method may be called from several threads.
class Scene {
 public:
  /// Throws Error on a bad grid, tolerance or margin. `margin_m` is how far inside its exact
  /// set every guarantee is read (core/certainty.h): the sonar's apex is kept that far away,
  /// forbidden shadows and obstacles are dilated by it, departure sets eroded by it, and the
  /// start set must lie that far inside BACKF.
  Scene(const Map& map, const HeadingGrid& grid, double tol_m, double margin_m = kDefaultMargin_m);
  ~Scene();
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  const Map& map() const { return map_; }
  const HeadingGrid& grid() const { return grid_; }
  double tol_m() const { return tol_; }
  double margin_m() const { return margin_; }
  /// Rays: twice the domain diameter, or the map's max_leg_length_m (bounded).
  const Reach& reach() const { return reach_; }
  /// Working domain D: bounding box of the map enlarged by 1.1·range_max (xmin, ymin, xmax, ymax).
  const std::array<double, 4>& domain() const { return domain_; }

  /// Landmarks then the targets (in the map's order): count, access, lookup (throws Error for
  /// an unknown id).
  int landmark_count() const { return static_cast<int>(landmarks_.size()); }
  const Landmark& landmark(int i) const { return landmarks_[i]; }
  int index_of(const std::string& id) const;
  /// Index of the map's target t (0: the target, or a tour's first target in map order).
  int target_index(int t = 0) const { return static_cast<int>(map_.landmarks.size()) + t; }
  int target_count() const { return static_cast<int>(map_.targets.size()); }
  bool is_target(int i) const { return i >= target_index(); }

  /// Registration slice of landmark i over grid cell k (any integer; cached per reduced k).
  const InOut<PolygonSet>& slice(int i, long k) const;
  /// A2D of landmark i (cached).
  const InOut<PolygonSet>& projection(int i) const;
  /// A box around A2D_out of landmark i (so around every slice of it): the landmark's box
  /// grown by its detection reach, computed without CGAL when the scene is built.
  const std::array<double, 4>& reach_box(int i) const { return reach_boxes_[i]; }
  /// Where a launch point whose first leg goes to landmark i is looked for: its reach box
  /// grown by range_max_m (so the first leg detects it within about two sonar ranges), within
  /// the domain.
  std::array<double, 4> launch_box(int i) const;
  /// The landmarks that may be met first on a leg from `from` (−1: the start) to `to`:
  /// every other landmark whose reach box meets the leg's box (cached).
  const std::vector<int>& leg_forbidden(int from, int to, const std::array<double, 4>& leg_box) const;
  /// BACK of landmark i's inner slice over cell k, within the domain (inner; cached).
  const PolygonSet& goal_back(int i, long k) const;
  /// Convex hull of landmark i's inner slice over cell k, in doubles (cached).
  const std::vector<Vec2>& slice_hull(int i, long k) const;
  /// A convex superset of landmark i's outer slice over cell k in doubles (cached): for
  /// quick selections only.
  const std::vector<Vec2>& outer_slice_hull(int i, long k) const;
  /// A convex superset of goal_back(i, k) in doubles, from the slice's hull alone (cached):
  /// for quick rejections only.
  const std::vector<Vec2>& goal_back_hull(int i, long k) const;
  /// front_region of landmark i's inner slice over cell k (outer; cached): where the
  /// forbidden areas that cast shadows lie.
  const PolygonSet& front_region(int i, long k) const;
  /// Dep of landmark i at the commanded heading of cell k (inner; cached): method 1
  /// ⋂_j P_in over the cone's cells, method 2 A2D_in.
  const PolygonSet& departure(int i, long k, DepartureMethod method) const;
  /// A convex superset of departure(i, k, method) in doubles (cached): quick rejections.
  const std::vector<Vec2>& departure_hull(int i, long k, DepartureMethod method) const;
  /// How many exact per-landmark sets are cached (slices count twice: inner and outer).
  std::size_t cached_sets() const;
  /// Estimated heap bytes of every cached exact set (the evictable per-landmark slices,
  /// BACKs, WBACKs and departure sets, and the kept prototypes and A2Ds): arrangement
  /// vertices × a bytes-per-vertex constant measured against the process's RSS.
  std::size_t cached_bytes() const;
  /// Keeps cached_bytes() within `max_bytes`: when it is over, evicts the least recently
  /// used (landmark, cell) slices, BACKs, WBACKs and departure sets until it is at most
  /// 3/4 of `max_bytes` (so that it does not run at every call) or nothing evictable is
  /// left. Evicted sets are rebuilt on demand, identical (point landmarks by translating
  /// the prototypes, which are never evicted, nor are the A2Ds). Returns the bytes freed.
  /// Not thread-safe: call it only while no other thread uses this Scene and no reference
  /// into it is held (the planner calls it between two edge evaluations of one worker).
  std::size_t trim_caches(std::size_t max_bytes) const;
  /// True if landmark i's slice over cell k is cached (does not count as a use).
  bool slice_is_cached(int i, long k) const;
  /// The obstacles (exact, as given).
  const PolygonSet& obstacles() const { return obstacles_; }
  /// The start set, outer side (the uncertainty disk's outer polygon, or the polygon).
  const PolygonSet& start_outer() const { return start_outer_; }
  /// The start set (or point) dilated by the square of half-side margin_m: what must lie in
  /// BACKF for a leg from the start.
  const PolygonSet& start_guard() const { return start_guard_; }
  /// True if the start is a single point (then start_point() is it).
  bool start_is_point() const;
  Point start_point() const;

 private:
  const Map& map_;
  HeadingGrid grid_;
  double tol_;
  double margin_;
  Reach reach_;
  std::array<double, 4> domain_{};
  std::vector<Landmark> landmarks_;
  PolygonSet obstacles_;
  PolygonSet start_outer_;
  PolygonSet start_guard_;
  template <class Key, class Value, class Compute>
  const Value& cached(std::map<Key, std::unique_ptr<Value>>& cache, const Key& key, Compute compute) const;

  // An evictable cache entry: the set, its estimated bytes and when it was last used (a
  // tick of use_clock_, under mutex_).
  template <class Value>
  struct Entry {
    std::unique_ptr<Value> value;
    std::size_t bytes = 0;
    std::uint64_t last_use = 0;
  };
  using CellKey = std::pair<int, long>;
  template <class Value>
  using LruCache = std::map<CellKey, Entry<Value>>;
  template <class Value, class Compute>
  const Value& lru_cached(LruCache<Value>& cache, const CellKey& key, Compute compute) const;
  template <class Value>
  void count_permanent(const Value& value) const;

  // Point landmarks with the same position error have the same slices, BACKs, WBACKs and
  // departure sets up to a translation (every construction is translation-equivariant: the
  // directions depend on the cell only). They are built once per (error class, cell) for a
  // landmark at the origin and translated — an exact isometry, so inner stays inner and
  // outer stays outer. point_class_[i] is the class of landmark i, −1 for a polygon.
  std::vector<int> point_class_;
  std::vector<Landmark> prototypes_;  // one point landmark at the origin per error class
  Vector offset(int i) const;
  const InOut<PolygonSet>& prototype_slice(int c, long cell) const;
  const PolygonSet& prototype_back(int c, long cell) const;
  const PolygonSet& prototype_front_region(int c, long cell) const;
  const PolygonSet& prototype_departure(int c, long cell) const;
  mutable std::map<std::pair<int, long>, std::unique_ptr<InOut<PolygonSet>>> prototype_slices_;
  mutable std::map<std::pair<int, long>, std::unique_ptr<PolygonSet>> prototype_backs_;
  mutable std::map<std::pair<int, long>, std::unique_ptr<PolygonSet>> prototype_front_regions_;
  mutable std::map<std::pair<int, long>, std::unique_ptr<PolygonSet>> prototype_departures_;

  mutable std::mutex mutex_;
  mutable std::uint64_t use_clock_ = 0;
  mutable std::size_t evictable_bytes_ = 0;  // sum of the LruCache entries' bytes
  mutable std::size_t permanent_bytes_ = 0;  // prototypes and A2Ds
  mutable LruCache<InOut<PolygonSet>> slices_;
  mutable std::map<int, std::unique_ptr<InOut<PolygonSet>>> projections_;
  std::vector<std::array<double, 4>> reach_boxes_;
  mutable std::map<std::pair<int, int>, std::unique_ptr<std::vector<int>>> leg_forbidden_;
  mutable LruCache<PolygonSet> backs_;
  mutable LruCache<PolygonSet> front_regions_;
  mutable LruCache<PolygonSet> departures_;
  mutable std::map<std::pair<int, long>, std::unique_ptr<std::vector<Vec2>>> slice_hulls_;
  mutable std::map<std::pair<int, long>, std::unique_ptr<std::vector<Vec2>>> back_hulls_;
  mutable std::map<std::pair<int, long>, std::unique_ptr<std::vector<Vec2>>> outer_slice_hulls_;
  // Keyed by (landmark, cell) for method 1 and (landmark, −1) for method 2.
  mutable std::map<std::pair<int, long>, std::unique_ptr<std::vector<Vec2>>> departure_hulls_;
};

/// What to compute for one leg.
struct LegQuery {
  std::optional<int> from;  ///< departure landmark; nothing = the start
  int to = 0;               ///< goal landmark
  long cell = 0;            ///< the commanded heading of this grid cell (HeadingGrid::commanded_deg)
  DepartureMethod method = DepartureMethod::SeeWhileLeaving;
  double relocation_error_m = 0;  ///< D = Dep ∩ (BACKF ⊖ disk(r))
  bool keep_layers = false;       ///< also fill back/wback for figures (slower)
  /// From the start only: BACKF over this box (xmin, ymin, xmax, ymax) instead of around the
  /// map's start — where a launch point may be (Scene::launch_box).
  std::optional<std::array<double, 4>> launch_box;
};

/// The sets of one leg. Guarantees come from `backf` and `departure` (inner sets).
struct LegSets {
  PolygonSet backf;      ///< ⋂_j G_j within the leg's region (inner)
  PolygonSet departure;  ///< the link set (Dep ∩ BACKF) ⊖ margin (inner); empty when no link
  PolygonSet dep;        ///< Dep alone (method 1: ⋂_j P_in; method 2: A2D_in) (inner; keep_layers only)
  PolygonSet back;       ///< ⋂_j BACK(goal) without forbidden areas (keep_layers only)
  PolygonSet wback;      ///< ⋃_j WBACK(O_front_j): what the forbidden areas remove (keep_layers)
  PolygonSet forbidden;  ///< ⋃_j O_out_j used (keep_layers only)
  std::vector<int> forbidden_landmarks;  ///< indices of the landmarks taken as forbidden
  bool start_inside = false;             ///< from = start: the start set ⊕ margin lies in BACKF
};

/// Cheap necessary condition for a link at the commanded heading of `cell`: the whole cone
/// [θd − α, θd + α] points from a disk enclosing `from`'s A2D_out towards a disk enclosing
/// `to`'s A2D_out. False means the link certainly does not exist (sound pruning).
bool heading_may_link(const Scene& scene, std::optional<int> from, int to, long cell);

/// An upper bound of area(D) from convex hulls in doubles (no exact work): 0 means the
/// link certainly does not exist at this heading (up to slivers of ~1e-9 m², whose loss
/// costs completeness, never soundness). For a leg from the start, the area of the start
/// region that may lie in BACKF.
double link_area_bound(const Scene& scene, const LegQuery& query);

/// Computes the sets of a leg. With `from` given, the work stops early once D is empty.
LegSets compute_leg(const Scene& scene, const LegQuery& query);

}  // namespace revisit::motion
