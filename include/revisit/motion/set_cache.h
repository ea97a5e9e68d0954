// revisit::motion::SetCache — the exact per-landmark sets of a Scene, built on demand and kept:
// registration slices and A2D (paper §III), BACK and front regions of a goal, departure sets
// (paper §IV-D-1). Point landmarks with the same position error share prototypes built once at
// the origin and translated. The least recently used (landmark, cell) sets can be evicted to
// keep a memory budget; they are then rebuilt, identical.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

#include "revisit/core/certainty.h"
#include "revisit/core/kernel.h"
#include "revisit/core/map.h"

namespace revisit::motion {

class Scene;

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
  /// The cache of `scene`'s sets; `scene` outlives it (it is the Scene's own).
  explicit SetCache(const Scene& scene);
  ~SetCache();
  SetCache(const SetCache&) = delete;
  SetCache& operator=(const SetCache&) = delete;

  /// Registration slice of landmark i over grid cell k (any integer; cached per reduced k).
  const InOut<PolygonSet>& slice(int i, long k) const;
  /// Landmark i's outer slice over cell k dilated by the margin square (outer): every start
  /// that may see i at t = 0, and every point within the margin of one.
  const OuterSet& seen_at_start(int i, long k) const;
  /// A2D of landmark i (cached, never evicted).
  const InOut<PolygonSet>& projection(int i) const;
  /// BACK of landmark i's inner slice over cell k, within the domain (inner).
  const InnerSet& goal_back(int i, long k) const;
  /// front_region of landmark i's inner slice over cell k (outer): where the forbidden areas
  /// that cast shadows lie.
  const OuterSet& front_region(int i, long k) const;
  /// Dep of landmark i at the commanded heading of cell k (inner): method 1 ⋂_j P_in over
  /// the cone's cells, method 2 A2D_in.
  const InnerSet& departure(int i, long k, DepartureMethod method) const;

  /// How many exact per-landmark sets are cached (slices count twice: inner and outer).
  std::size_t cached_sets() const;
  /// Estimated heap bytes of every cached exact set (the evictable per-landmark slices,
  /// BACKs, front regions and departure sets, and the kept prototypes and A2Ds): arrangement
  /// vertices × a bytes-per-vertex constant measured against the process's RSS.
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
  using CellKey = std::pair<int, long>;
  template <class Value>
  using LruCache = std::map<CellKey, Entry<Value>>;
  template <class Value, class Compute>
  const Value& lru_cached(LruCache<Value>& cache, const CellKey& key, Compute compute) const;
  template <class Value>
  void count_permanent(const Value& value) const;

  // Point landmarks with the same position error have the same slices, BACKs, front regions
  // and departure sets up to a translation (every construction is translation-equivariant:
  // the directions depend on the cell only). They are built once per (error class, cell) for
  // a landmark at the origin and translated — an exact isometry, so inner stays inner and
  // outer stays outer. point_class_[i] is the class of landmark i, −1 for a polygon.
  std::vector<int> point_class_;
  std::vector<Landmark> prototypes_;  // one point landmark at the origin per error class
  Vector offset(int i) const;
  const InOut<PolygonSet>& prototype_slice(int c, long cell) const;
  const InnerSet& prototype_back(int c, long cell) const;
  const OuterSet& prototype_front_region(int c, long cell) const;
  const InnerSet& prototype_departure(int c, long cell) const;
  const OuterSet& prototype_seen_at_start(int c, long cell) const;
  mutable std::map<CellKey, std::unique_ptr<InOut<PolygonSet>>> prototype_slices_;
  mutable std::map<CellKey, std::unique_ptr<InnerSet>> prototype_backs_;
  mutable std::map<CellKey, std::unique_ptr<OuterSet>> prototype_front_regions_;
  mutable std::map<CellKey, std::unique_ptr<InnerSet>> prototype_departures_;
  mutable std::map<CellKey, std::unique_ptr<OuterSet>> prototype_seen_at_start_;

  mutable std::mutex mutex_;
  mutable std::uint64_t use_clock_ = 0;
  mutable std::size_t evictable_bytes_ = 0;  // sum of the LruCache entries' bytes
  mutable std::size_t permanent_bytes_ = 0;  // prototypes and A2Ds
  mutable LruCache<InOut<PolygonSet>> slices_;
  mutable std::map<int, std::unique_ptr<InOut<PolygonSet>>> projections_;
  mutable LruCache<InnerSet> backs_;
  mutable LruCache<OuterSet> front_regions_;
  mutable LruCache<InnerSet> departures_;
  mutable LruCache<OuterSet> seen_at_start_;
};

}  // namespace revisit::motion
