#include "revisit/motion/set_cache.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "memo.h"
#include "plain_bounds.h"
#include "revisit/geometry/polygon_ops.h"
#include "revisit/geometry/sided_ops.h"
#include "revisit/motion/backprojection.h"
#include "revisit/motion/scene.h"
#include "revisit/registration/registration.h"

namespace revisit::motion {
namespace {

/// ⋂ of set(j) over the cone's cells, reading the cached sets in place (no copies): an
/// intersection of inner sets is inside the intersection of the true sets.
template <class SetOf>
InnerSet intersection_over_cone(const std::vector<long>& cone, SetOf set) {
  if (cone.size() == 1) return set(cone.front());
  PolygonSet dep = geometry::intersection(set(cone[0]).get(), set(cone[1]).get());
  for (std::size_t j = 2; j < cone.size() && !dep.is_empty(); ++j) dep.intersection(set(cone[j]).get());
  return InnerSet(std::move(dep));
}

}  // namespace

PrototypeSets::PrototypeSets(const Problem& problem, const Reach& reach,
                             const std::vector<Landmark>& landmarks)
    : problem_(problem), reach_(reach) {
  const long count = problem.grid().count();
  const int parts = count % 4 == 0 ? 4 : count % 2 == 0 ? 2 : 1;
  base_cells_ = count / parts;
  quarter_turns_per_part_ = 4 / parts;
  for (const Landmark& l : landmarks) {
    int c = -1;
    if (l.is_point()) {
      for (std::size_t p = 0; p < prototypes_.size() && c < 0; ++p)
        if (prototypes_[p].position_error_m == l.position_error_m) c = static_cast<int>(p);
      if (c < 0) {
        Landmark origin = l;
        origin.id = "prototype";
        origin.shape = {Vec2{0, 0}};
        c = static_cast<int>(prototypes_.size());
        prototypes_.push_back(origin);
      }
    }
    point_class_.push_back(c);
  }
}

PrototypeSets::~PrototypeSets() = default;

SetCache::SetCache(const Scene& scene, std::shared_ptr<const PrototypeSets> prototypes)
    : scene_(scene), prototypes_(std::move(prototypes)) {
  if (!prototypes_) {
    std::vector<Landmark> landmarks;
    for (int i = 0; i < scene.landmark_count(); ++i) landmarks.push_back(scene.landmark(i));
    prototypes_ = std::make_shared<const PrototypeSets>(scene.problem(), scene.reach(), landmarks);
  }
}

SetCache::~SetCache() = default;

template <class Key, class Value, class Compute>
const Value& SetCache::cached(std::map<Key, std::unique_ptr<Value>>& cache, const Key& key,
                              Compute compute) const {
  return detail::memoized(mutex_, cache, key, compute);
}

namespace {

// Heap bytes per arrangement vertex of a cached PolygonSet, all included: the DCEL's
// vertex, its two halfedges, the edges' curves and the faces, the lazy-exact points with
// their intervals, their exact rationals and construction DAG. Measured against the RSS of
// plans on the default map, Key West and paper-density and imaging fields (see README,
// "Memory budget"): the largest ratio seen, so the estimate errs high.
constexpr std::size_t kBytesPerVertex = 1300;

std::size_t estimated_bytes(const PolygonSet& set) {
  return 256 + kBytesPerVertex * set.arrangement().number_of_vertices();
}
template <class T>
std::size_t estimated_bytes(const Inner<T>& set) {
  return estimated_bytes(set.get());
}
template <class T>
std::size_t estimated_bytes(const Outer<T>& set) {
  return estimated_bytes(set.get());
}
std::size_t estimated_bytes(const InOut<PolygonSet>& pair) {
  return estimated_bytes(pair.inner) + estimated_bytes(pair.outer);
}

}  // namespace

template <class Value>
void SetCache::count_permanent(const Value& value) const {
  const std::size_t bytes = estimated_bytes(value);
  std::lock_guard<std::mutex> lock(mutex_);
  permanent_bytes_ += bytes;
}

template <class Value, class Compute>
const Value& SetCache::lru_cached(LruCache<Value>& cache, const CellKey& key, Compute compute) const {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = cache.find(key);
    if (it != cache.end()) {
      it->second.last_use = ++use_clock_;
      return *it->second.value;
    }
  }
  // Computed outside the lock; a race computes the same value twice and keeps the first.
  Entry<Value> entry;
  entry.value = std::make_unique<Value>(compute());
  entry.bytes = estimated_bytes(*entry.value);
  std::lock_guard<std::mutex> lock(mutex_);
  entry.last_use = ++use_clock_;
  auto [it, inserted] = cache.emplace(key, std::move(entry));
  if (inserted)
    evictable_bytes_ += it->second.bytes;
  else
    it->second.last_use = use_clock_;
  return *it->second.value;
}

std::size_t SetCache::cached_sets() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return 2 * slices_.size() + outer_slices_.size() + backs_.size() + front_regions_.size() +
         front_region_prototypes_.size() + departures_.size() + seen_at_start_.size();
}

std::size_t SetCache::cached_bytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return evictable_bytes_ + permanent_bytes_ + prototypes_->bytes();
}

namespace {

/// The key of the sets of a span of headings: the course cell {first, span}, reduced.
CourseCell key_of(const HeadingGrid& grid, const CellSpan& span) {
  return grid.reduce(CourseCell{span.first, 1, span});
}
/// The key of the sets of the commanded heading of cell k, reduced.
CourseCell key_of(const HeadingGrid& grid, long k) { return key_of(grid, CellSpan{k, 1}); }
/// `c` moved by `cells` cells, its sensor span with it.
CourseCell shifted(CourseCell c, long cells) {
  c.cell += cells;
  c.sensor.first += cells;
  return c;
}

}  // namespace

bool SetCache::slice_is_cached(int i, long k) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return slices_.count(CellKey{i, key_of(scene_.grid(), k)}) > 0;
}

std::size_t SetCache::trim(std::size_t max_bytes) const {
  const std::size_t prototype_bytes = prototypes_->bytes();
  std::lock_guard<std::mutex> lock(mutex_);
  const std::size_t permanent = permanent_bytes_ + prototype_bytes;
  if (evictable_bytes_ + permanent <= max_bytes) return 0;
  const std::size_t goal = max_bytes / 4 * 3;
  // Every evictable entry by its last use; the oldest go first. The ticks are unique, so
  // the order (and what is evicted) does not depend on the maps' layout.
  std::vector<std::pair<std::uint64_t, std::function<std::size_t()>>> entries;
  auto collect = [&](auto& cache) {
    for (auto it = cache.begin(); it != cache.end(); ++it)
      entries.push_back({it->second.last_use, [&cache, it] {
                           const std::size_t bytes = it->second.bytes;
                           cache.erase(it);
                           return bytes;
                         }});
  };
  collect(slices_);
  collect(outer_slices_);
  collect(backs_);
  collect(front_regions_);
  collect(front_region_prototypes_);
  collect(departures_);
  collect(seen_at_start_);
  std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::size_t freed = 0;
  for (auto& [tick, erase] : entries) {
    if (evictable_bytes_ + permanent <= goal) break;
    const std::size_t bytes = erase();
    evictable_bytes_ -= bytes;
    freed += bytes;
  }
  return freed;
}

Vector SetCache::offset(int i) const {
  return geometry::exact_point(scene_.landmark(i).shape.front()) - Point(0, 0);
}

namespace {

InOut<PolygonSet> turned(const InOut<PolygonSet>& s, int quarter_turns) {
  return {geometry::rotated_quarter_turns(s.inner, quarter_turns),
          geometry::rotated_quarter_turns(s.outer, quarter_turns)};
}
template <class Set>
Set turned(const Set& s, int quarter_turns) {
  return geometry::rotated_quarter_turns(s, quarter_turns);
}

/// A reader that copies the stored set (one type, so that read() recursing with it ends).
struct CopyOf {
  template <class Value>
  Value operator()(const Value& v) const {
    return v;
  }
};

}  // namespace

template <class Value, class Build, class Read>
auto PrototypeSets::read(std::map<CellKey, std::unique_ptr<Value>>& sets, int c, const CourseCell& k,
                         Build build, Read read) const {
  const CourseCell cell = problem_.grid().reduce(k);
  const CellKey key{c, cell};
  {
    std::shared_lock<std::shared_mutex> lock(mutex_);
    auto it = sets.find(key);
    if (it != sets.end()) return read(*it->second);
  }
  // Cells outside the first part of the turn are the exact rotations of the first part's.
  const long part = cell.cell / base_cells_;
  auto value = std::make_unique<Value>(
      part == 0 ? build(cell)
                : turned(this->read(sets, c, shifted(cell, -part * base_cells_), build, CopyOf{}),
                         static_cast<int>(part) * quarter_turns_per_part_));
  const std::size_t bytes = estimated_bytes(*value);
  {
    std::unique_lock<std::shared_mutex> lock(mutex_);
    if (sets.emplace(key, std::move(value)).second) bytes_ += bytes;
  }
  std::shared_lock<std::shared_mutex> lock(mutex_);
  return read(*sets.find(key)->second);
}

InOut<PolygonSet> PrototypeSets::slice_copy(int c, const CellSpan& span) const {
  return read(
      slices_, c, key_of(problem_.grid(), span), [&](const CourseCell& k) { return new_slice(c, k.sensor); },
      CopyOf{});
}

InOut<PolygonSet> PrototypeSets::new_slice(int c, const CellSpan& span) const {
  return registration::registration_slice(problem_.map().sensor, prototypes_[c], problem_.grid().span(span),
                                          problem_.tol_m(), problem_.margin_m());
}

InOut<PolygonSet> PrototypeSets::slice(int c, const CellSpan& span, const Vector& v) const {
  return read(
      slices_, c, key_of(problem_.grid(), span), [&](const CourseCell& k) { return new_slice(c, k.sensor); },
      [&](const InOut<PolygonSet>& p) {
        return InOut<PolygonSet>{geometry::translated(p.inner, v), geometry::translated(p.outer, v)};
      });
}

OuterSet PrototypeSets::outer_slice(int c, const CellSpan& span, const Vector& v) const {
  return read(
      slices_, c, key_of(problem_.grid(), span), [&](const CourseCell& k) { return new_slice(c, k.sensor); },
      [&](const InOut<PolygonSet>& p) { return OuterSet(geometry::translated(p.outer, v)); });
}

InnerSet PrototypeSets::back(int c, const CourseCell& cell, const Vector& v) const {
  return read(
      backs_, c, cell,
      [&](const CourseCell& k) {
        return strong_backprojection(slice_copy(c, k.sensor).inner, problem_.grid().courses(k), reach_);
      },
      [&](const InnerSet& p) { return geometry::translated(p, v); });
}

OuterSet PrototypeSets::front_region_copy(int c, const CourseCell& cell) const {
  return read(
      front_regions_, c, cell,
      [&](const CourseCell& k) {
        return motion::front_region(slice_copy(c, k.sensor).inner, problem_.grid().courses(k), reach_,
                                    problem_.margin_m());
      },
      CopyOf{});
}

InnerSet PrototypeSets::departure(int c, long cell, const Vector& v) const {
  return read(
      departures_, c, key_of(problem_.grid(), cell),
      [&](const CourseCell& key) {
        const long k = key.cell;
        const std::vector<long> cone = problem_.grid().cone_cells(k);
        std::vector<InnerSet> slices;
        for (long j : cone) slices.push_back(slice_copy(c, CellSpan{j, 1}).inner);
        return intersection_over_cone(cone, [&](long j) -> const InnerSet& {
          return slices[static_cast<std::size_t>(std::find(cone.begin(), cone.end(), j) - cone.begin())];
        });
      },
      [&](const InnerSet& p) { return geometry::translated(p, v); });
}

OuterSet PrototypeSets::seen_at_start(int c, const CellSpan& span, const Vector& v) const {
  return read(
      seen_at_start_, c, key_of(problem_.grid(), span),
      [&](const CourseCell& k) {
        return geometry::dilate_square(slice_copy(c, k.sensor).outer, problem_.margin_m());
      },
      [&](const OuterSet& p) { return geometry::translated(p, v); });
}

std::size_t PrototypeSets::bytes() const {
  std::shared_lock<std::shared_mutex> lock(mutex_);
  return bytes_;
}

const OuterSet& SetCache::seen_at_start(int i, const CellSpan& span) const {
  const CourseCell key = key_of(scene_.grid(), span);
  return lru_cached(seen_at_start_, CellKey{i, key}, [&] {
    if (const int c = prototypes_->class_of(i); c >= 0)
      return prototypes_->seen_at_start(c, key.sensor, offset(i));
    return geometry::dilate_square(slice(i, key.sensor).outer, scene_.margin_m());
  });
}

const InOut<PolygonSet>& SetCache::slice(int i, const CellSpan& span) const {
  const CourseCell key = key_of(scene_.grid(), span);
  return lru_cached(slices_, CellKey{i, key}, [&] {
    if (const int c = prototypes_->class_of(i); c >= 0) return prototypes_->slice(c, key.sensor, offset(i));
    return registration::registration_slice(scene_.landmark(i),
                                            sectors(key.sensor, scene_.landmark(i).position_error_m));
  });
}

const registration::SliceSectors& SetCache::sectors(const CellSpan& span, double position_error_m) const {
  const CourseCell key = key_of(scene_.grid(), span);
  return cached(sectors_, std::pair{key, position_error_m}, [&] {
    registration::SliceSectors s =
        registration::slice_sectors(scene_.map().sensor, scene_.grid().span(key.sensor), position_error_m,
                                    scene_.tol_m(), scene_.margin_m());
    count_permanent(s.every);
    count_permanent(s.some);
    return s;
  });
}

const OuterSet& SetCache::outer_slice(int i, const CellSpan& span) const {
  const int c = prototypes_->class_of(i);
  if (c < 0) return slice(i, span).outer;  // built with its inner slice
  const CourseCell key = key_of(scene_.grid(), span);
  return lru_cached(outer_slices_, CellKey{i, key},
                    [&] { return prototypes_->outer_slice(c, key.sensor, offset(i)); });
}

const InOut<PolygonSet>& SetCache::projection(int i) const {
  return cached(projections_, i, [&] {
    InOut<PolygonSet> a2d = registration::projection_2d(scene_.map().sensor, scene_.landmark(i),
                                                        scene_.tol_m(), scene_.margin_m());
    count_permanent(a2d);
    return a2d;
  });
}

const InnerSet& SetCache::goal_back(int i, const CourseCell& k) const {
  const CourseCell cell = scene_.grid().reduce(k);
  return lru_cached(backs_, CellKey{i, cell}, [&] {
    // A point landmark's BACK is the translate of its class's; no clipping needed (the
    // link path intersects it with the departure region anyway).
    if (const int c = prototypes_->class_of(i); c >= 0) return prototypes_->back(c, cell, offset(i));
    // Clipping to the domain only removes points: still an inner set.
    return geometry::clipped(
        strong_backprojection(slice(i, cell.sensor).inner, scene_.grid().courses(cell), scene_.reach()),
        detail::box_set(scene_.domain(), 0));
  });
}

OuterSet SetCache::front_region_within(int i, const CourseCell& k, const Box& box) const {
  const CourseCell cell = scene_.grid().reduce(k);
  const int c = prototypes_->class_of(i);
  if (c < 0) {
    const OuterSet& region = lru_cached(front_regions_, CellKey{i, cell}, [&] {
      return motion::front_region(slice(i, cell.sensor).inner, scene_.grid().courses(cell), scene_.reach(),
                                  scene_.margin_m());
    });
    return geometry::clipped(region, detail::box_set(box, 0));
  }
  // This cache's own copy of the class's region (an overlay marks its operands, so the shared
  // one is only ever copied), clipped to the box moved to the origin, each side rounded
  // outward (a subtraction of doubles is off by half an ulp at most), then moved back.
  const OuterSet& at_origin = lru_cached(front_region_prototypes_, CellKey{c, cell},
                                         [&] { return prototypes_->front_region_copy(c, cell); });
  const Vec2 v = scene_.landmark(i).shape.front();
  auto down = [](double x) { return std::nextafter(x, -HUGE_VAL); };
  auto up = [](double x) { return std::nextafter(x, HUGE_VAL); };
  const Box moved =
      Box::corners(down(box.xmin - v.x), down(box.ymin - v.y), up(box.xmax - v.x), up(box.ymax - v.y));
  return geometry::translated(geometry::clipped(at_origin, detail::box_set(moved, 0)), offset(i));
}

const InnerSet& SetCache::departure(int i, long k, DepartureMethod method) const {
  if (method == DepartureMethod::TurnOnTheSpot) return projection(i).inner;
  const long cell = scene_.grid().reduce(k);
  return lru_cached(departures_, CellKey{i, key_of(scene_.grid(), cell)}, [&] {
    if (const int c = prototypes_->class_of(i); c >= 0) return prototypes_->departure(c, cell, offset(i));
    // Method 1: the departure landmark is seen at departure whatever the true heading.
    return intersection_over_cone(scene_.grid().cone_cells(cell),
                                  [&](long j) -> const InnerSet& { return slice(i, j).inner; });
  });
}

}  // namespace revisit::motion
