// revisit::motion::SetCache — the exact per-landmark sets of a Scene, built on demand and kept:
// registration slices and A2D (paper §III), BACK and front regions of a goal, departure sets
// (paper §IV-D-1). Point landmarks with the same position error share prototypes built once at
// the origin and translated (PrototypeSets, shared by the Scenes of every worker thread). The
// least recently used (landmark, cell) sets can be evicted to keep a memory budget; they are
// then rebuilt, identical.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <shared_mutex>
#include <utility>
#include <vector>

#include "revisit/core/box.h"
#include "revisit/core/certainty.h"
#include "revisit/core/kernel.h"
#include "revisit/core/map.h"
#include "revisit/motion/backprojection.h"
#include "revisit/motion/headings.h"
#include "revisit/motion/problem.h"
#include "revisit/registration/registration.h"

namespace revisit::motion {

class Scene;

/// Point landmarks with the same position error have the same slices, BACKs, front regions,
/// departure sets and starts-seen sets up to a translation (every construction is
/// translation-equivariant: the directions depend on the cell only). They are built once per
/// (error class, cell) for a landmark at the origin and handed out translated — an exact
/// isometry, so inner stays inner and outer stays outer. The same holds for the rotations
/// by quarter turns, which are exact too (negations and swaps) and map the grid's cells onto
/// cells when 90° (or 180°) is a whole number of cells: only the first quarter (or half) of
/// the turn's cells is built, and every other cell's sets are its first-part cell's, turned.
/// The true sets are equivariant (a point landmark, a disk of position error, a sensor and a
/// compass error symmetric about the heading, margins by an axis-aligned square), so the
/// turned sets are certified for the cell they are turned to.
///
/// One store serves the Scenes of all worker threads. CGAL's overlays write into their
/// operands (they squat each vertex's incidence pointer while they sweep), so a stored
/// prototype is never an operand: every reader copies it (translated, or as it is for the
/// builder of another prototype) under the shared lock, and copying only reads. Builders hold
/// no lock (workers build different prototypes side by side); storing takes the exclusive
/// one, and a race builds a prototype twice and keeps the first.
class PrototypeSets {
 public:
  /// For `landmarks` (the Scene's order) of `problem`, with the Scene's ray reach.
  PrototypeSets(const Problem& problem, const Reach& reach, const std::vector<Landmark>& landmarks);
  ~PrototypeSets();
  PrototypeSets(const PrototypeSets&) = delete;
  PrototypeSets& operator=(const PrototypeSets&) = delete;

  /// The error class of landmark i (−1: a polygon, which has no prototype).
  int class_of(int i) const { return point_class_[i]; }
  /// Class c's sets, translated by v; built first if need be: the slice and the starts seen
  /// over a span of headings, BACK over a course cell (its directions, and its sensor span's
  /// slice), the departure set at the commanded heading of cell k.
  InOut<PolygonSet> slice(int c, const CellSpan& span, const Vector& v) const;
  OuterSet outer_slice(int c, const CellSpan& span, const Vector& v) const;
  InnerSet back(int c, const CourseCell& cell, const Vector& v) const;
  /// The front region at the origin (a copy of its own for the caller: see
  /// SetCache::front_region_within).
  OuterSet front_region_copy(int c, const CourseCell& cell) const;
  InnerSet departure(int c, long k, const Vector& v) const;
  OuterSet seen_at_start(int c, const CellSpan& span, const Vector& v) const;
  /// Estimated heap bytes of the prototypes built so far (never evicted).
  std::size_t bytes() const;

 private:
  const Problem problem_;
  const Reach reach_;
  std::vector<int> point_class_;
  std::vector<Landmark> prototypes_;  // one point landmark at the origin per error class

  // The grid's cells [0, count) fall into 4 (count a multiple of 4), 2 (even) or 1 parts of
  // base_cells_ cells each; cell p·base_cells_ + r is cell r turned by p·quarter_turns_per_part_
  // (and so is a course cell's sensor span, which moves with it).
  long base_cells_ = 1;
  int quarter_turns_per_part_ = 4;

  using CellKey = std::pair<int, CourseCell>;
  /// read(stored value of class c over course cell k (reduced)), under the shared lock; the
  /// value is built first if it is missing (no lock held) — by build(cell) in the first part of
  /// the turn, else by turning the first part's — and stored. Sets of a span are keyed by the
  /// course cell {span.first, span}, of a commanded heading k by {k, {k, 1}}.
  template <class Value, class Build, class Read>
  auto read(std::map<CellKey, std::unique_ptr<Value>>& sets, int c, const CourseCell& k, Build build,
            Read read) const;
  /// Class c's slice over `span`: built anew, and a copy of the stored one (for the builders
  /// of the other prototypes).
  InOut<PolygonSet> new_slice(int c, const CellSpan& span) const;
  InOut<PolygonSet> slice_copy(int c, const CellSpan& span) const;

  mutable std::shared_mutex mutex_;
  mutable std::size_t bytes_ = 0;
  mutable std::map<CellKey, std::unique_ptr<InOut<PolygonSet>>> slices_;
  mutable std::map<CellKey, std::unique_ptr<InnerSet>> backs_;
  mutable std::map<CellKey, std::unique_ptr<OuterSet>> front_regions_;
  mutable std::map<CellKey, std::unique_ptr<InnerSet>> departures_;
  mutable std::map<CellKey, std::unique_ptr<OuterSet>> seen_at_start_;
};

/// How the vehicle leaves a landmark (paper §IV-D-1).
enum class DepartureMethod {
  SeeWhileLeaving = 1,  ///< method 1: leave at the commanded heading while seeing it
  TurnOnTheSpot = 2,    ///< method 2: see it (range only), turn on the spot, leave
};

/// Every const method may be called from several threads (a mutex guards the maps; a race
/// computes a set twice and keeps the first), but the returned sets must not be read by two
/// threads at once: see Scene.
class SetCache {
 public:
  /// The cache of `scene`'s sets; `scene` outlives it (it is the Scene's own). The point
  /// landmarks' prototypes come from `prototypes` (shared with other Scenes of the same
  /// Problem), or from a store of its own when it is null.
  explicit SetCache(const Scene& scene, std::shared_ptr<const PrototypeSets> prototypes = nullptr);
  ~SetCache();
  SetCache(const SetCache&) = delete;
  SetCache& operator=(const SetCache&) = delete;

  /// Registration slice of landmark i over grid cell k, or over a span of cells (any
  /// integers; cached per reduced span).
  const InOut<PolygonSet>& slice(int i, long k) const { return slice(i, CellSpan{k, 1}); }
  const InOut<PolygonSet>& slice(int i, const CellSpan& span) const;
  /// The outer slice alone: for a point landmark, its class's translated without the inner
  /// one (a launch region reads the forbidden landmarks' outer slices thousands of times and
  /// none of their inner ones: translating both was half of its slices' time and memory).
  const OuterSet& outer_slice(int i, const CellSpan& span) const;
  /// Landmark i's outer slice over a span of headings dilated by the margin square (outer):
  /// every start that may see i at t = 0 with such a heading, and every point within the
  /// margin of one.
  const OuterSet& seen_at_start(int i, const CellSpan& span) const;
  const OuterSet& seen_at_start(int i, long k) const { return seen_at_start(i, CellSpan{k, 1}); }
  /// A2D of landmark i (cached, never evicted).
  const InOut<PolygonSet>& projection(int i) const;
  /// BACK over course cell c's directions of landmark i's inner slice over c's sensor span,
  /// within the domain (inner).
  const InnerSet& goal_back(int i, const CourseCell& c) const;
  /// front_region over course cell c's directions of landmark i's inner slice over c's
  /// sensor span (outer: where the forbidden areas that cast shadows lie), within `box`
  /// (rounded outward by an ulp or so). Shadows only ever need it within a box around their
  /// leg, and the whole region runs the reach behind the goal: a point landmark's is its
  /// class's clipped at the origin and then translated, not translated whole (which was 3 %
  /// of a launch region and 50 MB of cache per worker).
  OuterSet front_region_within(int i, const CourseCell& c, const Box& box) const;
  /// The same over grid cell k in still water: its directions and its own headings.
  const InnerSet& goal_back(int i, long k) const { return goal_back(i, CourseCell{k, 1, {k, 1}}); }
  OuterSet front_region_within(int i, long k, const Box& box) const {
    return front_region_within(i, CourseCell{k, 1, {k, 1}}, box);
  }
  /// Dep of landmark i at the commanded heading of cell k (inner): method 1 ⋂_j P_in over
  /// the cone's cells, method 2 A2D_in.
  const InnerSet& departure(int i, long k, DepartureMethod method) const;

  /// How many exact per-landmark sets are cached (slices count twice: inner and outer).
  std::size_t cached_sets() const;
  /// Estimated heap bytes of every cached exact set (the evictable per-landmark slices,
  /// BACKs, front regions and departure sets, and the kept prototypes and A2Ds): arrangement
  /// vertices × a bytes-per-vertex constant measured against the process's RSS. Shared
  /// prototypes count in full in every Scene that shares them (the estimate errs high).
  std::size_t cached_bytes() const;
  /// Keeps cached_bytes() within `max_bytes`: when it is over, evicts the least recently
  /// used (landmark, cell) sets until it is at most 3/4 of `max_bytes` (so that it does not
  /// run at every call) or nothing evictable is left. Evicted sets are rebuilt on demand,
  /// identical (point landmarks by translating the prototypes, which are never evicted, nor
  /// are the A2Ds). Returns the bytes freed. Not thread-safe: call it only while no other
  /// thread uses this cache and no reference into it is held (the planner calls it between
  /// two edge evaluations of one worker).
  std::size_t trim(std::size_t max_bytes) const;
  /// True if landmark i's slice over cell k is cached (does not count as a use).
  bool slice_is_cached(int i, long k) const;
  /// The point-landmark prototypes (to share with the Scene of another worker).
  const std::shared_ptr<const PrototypeSets>& prototypes() const { return prototypes_; }

 private:
  const Scene& scene_;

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
  using CellKey = std::pair<int, CourseCell>;
  template <class Value>
  using LruCache = std::map<CellKey, Entry<Value>>;
  template <class Value, class Compute>
  const Value& lru_cached(LruCache<Value>& cache, const CellKey& key, Compute compute) const;
  template <class Value>
  void count_permanent(const Value& value) const;

  std::shared_ptr<const PrototypeSets> prototypes_;
  Vector offset(int i) const;
  /// The sectors of the polygons' slices over `span` for a position error. Kept: a few small
  /// sets per span, where building them for every polygon and span was 5 % of a launch region
  /// on a map of polygons.
  const registration::SliceSectors& sectors(const CellSpan& span, double position_error_m) const;

  mutable std::mutex mutex_;
  mutable std::uint64_t use_clock_ = 0;
  mutable std::size_t evictable_bytes_ = 0;  // sum of the LruCache entries' bytes
  mutable std::size_t permanent_bytes_ = 0;  // A2Ds
  mutable LruCache<InOut<PolygonSet>> slices_;
  mutable LruCache<OuterSet> outer_slices_;  ///< of the point landmarks (a polygon's: in slices_)
  mutable std::map<int, std::unique_ptr<InOut<PolygonSet>>> projections_;
  mutable std::map<std::pair<CourseCell, double>, std::unique_ptr<registration::SliceSectors>> sectors_;
  mutable LruCache<InnerSet> backs_;
  mutable LruCache<OuterSet> front_regions_;            ///< of the polygons, by landmark
  mutable LruCache<OuterSet> front_region_prototypes_;  ///< of the classes, this cache's copies
  mutable LruCache<InnerSet> departures_;
  mutable LruCache<OuterSet> seen_at_start_;
};

}  // namespace revisit::motion
