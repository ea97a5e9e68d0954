#include "revisit/motion/leg.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "revisit/core/error.h"
#include "revisit/geometry/polygon_ops.h"
#include "revisit/geometry/shapes.h"
#include "revisit/registration/registration.h"

namespace revisit::motion {
namespace {

using Box = std::array<double, 4>;  // xmin, ymin, xmax, ymax

void extend(Box& b, double x, double y, double margin) {
  b[0] = std::min(b[0], x - margin);
  b[1] = std::min(b[1], y - margin);
  b[2] = std::max(b[2], x + margin);
  b[3] = std::max(b[3], y + margin);
}

Box empty_box() { return {HUGE_VAL, HUGE_VAL, -HUGE_VAL, -HUGE_VAL}; }

Box merge(const Box& a, const Box& b) {
  return {std::min(a[0], b[0]), std::min(a[1], b[1]), std::max(a[2], b[2]), std::max(a[3], b[3])};
}

bool overlap(const Box& a, const Box& b) {
  return a[0] <= b[2] && b[0] <= a[2] && a[1] <= b[3] && b[1] <= a[3];
}

Box box_of(const PolygonSet& set) {
  auto b = geometry::bounding_box(set);
  return b ? *b : empty_box();
}

PolygonSet box_set(const Box& b, double margin) {
  return PolygonSet(
      geometry::box_polygon(FT(b[0] - margin), FT(b[1] - margin), FT(b[2] + margin), FT(b[3] + margin)));
}

/// A convex polygon in doubles, counter-clockwise: only for quick rejections.
using ConvexRing = std::vector<Vec2>;

double cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

/// Convex hull (Andrew's monotone chain) of points, in doubles.
ConvexRing plain_hull_of(std::vector<Vec2> p) {
  std::sort(p.begin(), p.end(),
            [](const Vec2& a, const Vec2& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  if (p.size() < 3) return p;
  ConvexRing h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}

/// Points whose convex hull holds the arc of radius r over bearings [lo, hi] (degrees, at
/// most 180° apart) reflected through the origin, as −S is: tangent points on a circle of
/// radius r / cos(step/2), plus a micrometre for the rounding.
std::vector<Vec2> reversed_arc_cover(double lo, double hi, double r) {
  const int n = std::max(1, static_cast<int>(std::ceil((hi - lo) / 10)));
  const double step = (hi - lo) / n * M_PI / 180;
  const double radius = r / std::cos(step / 2) + 1e-6;
  std::vector<Vec2> points;
  for (int s = 0; s <= n; ++s) {
    const double phi = lo * M_PI / 180 + s * step;
    points.push_back({-radius * std::cos(phi), -radius * std::sin(phi)});
  }
  return points;
}

/// Convex hull of a set's vertices, in doubles.
ConvexRing plain_hull(const PolygonSet& set) {
  std::vector<Vec2> p;
  for (const PlainPolygon& poly : geometry::to_plain(set))
    p.insert(p.end(), poly.outer.begin(), poly.outer.end());
  return plain_hull_of(std::move(p));
}

/// hull(shape ⊕ points ⊕ [−m, m]²) in doubles: the pairwise sums of a landmark's vertices
/// and the points (each grown to a square of half-side m when m > 0).
ConvexRing hull_of_sums(const std::vector<Vec2>& shape, const std::vector<Vec2>& points, double m) {
  std::vector<Vec2> sums;
  for (const Vec2& b : shape)
    for (const Vec2& v : points) {
      if (m > 0) {
        for (const Vec2& d : {Vec2{-m, -m}, Vec2{m, -m}, Vec2{m, m}, Vec2{-m, m}})
          sums.push_back({b.x + v.x + d.x, b.y + v.y + d.y});
      } else {
        sums.push_back({b.x + v.x, b.y + v.y});
      }
    }
  return plain_hull_of(std::move(sums));
}

/// Clips a convex polygon by a convex clipper (Sutherland–Hodgman).
ConvexRing clip(const ConvexRing& subject, const ConvexRing& clipper) {
  ConvexRing out = subject;
  for (std::size_t i = 0; i < clipper.size() && !out.empty(); ++i) {
    const Vec2 a = clipper[i], b = clipper[(i + 1) % clipper.size()];
    ConvexRing in;
    in.swap(out);
    for (std::size_t j = 0; j < in.size(); ++j) {
      const Vec2 p = in[j], q = in[(j + 1) % in.size()];
      const double cp = cross(a, b, p), cq = cross(a, b, q);
      if (cp >= 0) out.push_back(p);
      if ((cp >= 0) != (cq >= 0)) {
        const double t = cp / (cp - cq);
        out.push_back({p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)});
      }
    }
  }
  return out;
}

/// ⋂ of set(j) over the cone's cells, reading the cached sets in place (no copies).
template <class SetOf>
PolygonSet intersection_over_cone(const std::vector<long>& cone, SetOf set) {
  if (cone.size() == 1) return set(cone.front());
  PolygonSet dep = geometry::intersection(set(cone[0]), set(cone[1]));
  for (std::size_t j = 2; j < cone.size() && !dep.is_empty(); ++j) dep.intersection(set(cone[j]));
  return dep;
}

double ring_area(const ConvexRing& r) {
  double a = 0;
  for (std::size_t i = 0; i < r.size(); ++i)
    a += r[i].x * r[(i + 1) % r.size()].y - r[(i + 1) % r.size()].x * r[i].y;
  return a / 2;
}

}  // namespace

Scene::Scene(const Map& map, const HeadingGrid& grid, double tol_m, double margin_m)
    : map_(map), grid_(grid), tol_(tol_m), margin_(margin_m) {
  if (!(tol_m > 0 && std::isfinite(tol_m))) throw Error("--tol-m: must be a positive number of metres");
  // At most half a metre: the forbidden-landmark selections look a metre around each leg.
  if (!(margin_m > 0 && margin_m <= 0.5))
    throw Error(
        "--margin-m: must be in (0, 0.5] metres (a guarantee is never read on a boundary: 0 is not allowed)");
  landmarks_ = map.landmarks;
  landmarks_.insert(landmarks_.end(), map.targets.begin(), map.targets.end());

  Box d = empty_box();
  for (const Landmark& l : landmarks_)
    for (const Vec2& v : l.shape) extend(d, v.x, v.y, l.position_error_m);
  for (const Vec2& v : map.start.shape) extend(d, v.x, v.y, map.start.radius_m);
  for (const Obstacle& o : map.obstacles)
    for (const Vec2& v : o.polygon) extend(d, v.x, v.y, 0);
  const double margin = 1.1 * map.sensor.range_max_m;
  domain_ = {d[0] - margin, d[1] - margin, d[2] + margin, d[3] + margin};
  const double diameter = std::hypot(domain_[2] - domain_[0], domain_[3] - domain_[1]);
  reach_ =
      map.motion.max_leg_length_m ? Reach{*map.motion.max_leg_length_m, true} : Reach{2 * diameter, false};

  // Every slice and A2D of a landmark lies within Rmax + e of it, up to the outer arcs'
  // excess (≤ tol for the sector, ≤ tol more for the dilation by e) and the grid rounding:
  // a margin of 2·tol + 1 cm on top covers them.
  for (const Landmark& l : landmarks_) {
    Box b = empty_box();
    for (const Vec2& v : l.shape)
      extend(b, v.x, v.y, map.sensor.range_max_m + l.position_error_m + 2 * tol_m + 0.01);
    reach_boxes_.push_back(b);
  }

  for (const Landmark& l : landmarks_) {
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

  std::vector<PolygonSet> obstacle_sets;
  for (const Obstacle& o : map.obstacles) obstacle_sets.emplace_back(geometry::make_polygon(o.polygon));
  obstacles_ = geometry::join_all(obstacle_sets);

  if (map.start.is_point()) {
    if (map.start.radius_m > 0)
      start_outer_ = PolygonSet(
          geometry::disk(geometry::exact_point(map.start.shape.front()), map.start.radius_m, tol_m).outer);
  } else {
    start_outer_ = PolygonSet(geometry::make_polygon(map.start.shape));
  }
  if (start_outer_.is_empty()) {
    const Point s = start_point();
    start_guard_ = PolygonSet(
        geometry::box_polygon(s.x() - margin_m, s.y() - margin_m, s.x() + margin_m, s.y() + margin_m));
  } else {
    start_guard_ = geometry::dilate_square(start_outer_, margin_m);
  }
}

Scene::~Scene() = default;

int Scene::index_of(const std::string& id) const {
  for (int i = 0; i < landmark_count(); ++i)
    if (landmarks_[i].id == id) return i;
  map_.landmark(id);  // throws the error that lists the known ids
  return -1;
}

bool Scene::start_is_point() const { return map_.start.is_point() && map_.start.radius_m <= 0; }

Point Scene::start_point() const { return geometry::exact_point(map_.start.shape.front()); }

template <class Key, class Value, class Compute>
const Value& Scene::cached(std::map<Key, std::unique_ptr<Value>>& cache, const Key& key,
                           Compute compute) const {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = cache.find(key);
    if (it != cache.end()) return *it->second;
  }
  // Computed outside the lock; a race computes the same value twice and keeps the first.
  auto value = std::make_unique<Value>(compute());
  std::lock_guard<std::mutex> lock(mutex_);
  return *cache.emplace(key, std::move(value)).first->second;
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
std::size_t estimated_bytes(const InOut<PolygonSet>& pair) {
  return estimated_bytes(pair.inner) + estimated_bytes(pair.outer);
}

}  // namespace

template <class Value>
void Scene::count_permanent(const Value& value) const {
  const std::size_t bytes = estimated_bytes(value);
  std::lock_guard<std::mutex> lock(mutex_);
  permanent_bytes_ += bytes;
}

template <class Value, class Compute>
const Value& Scene::lru_cached(LruCache<Value>& cache, const CellKey& key, Compute compute) const {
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

std::size_t Scene::cached_sets() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return 2 * slices_.size() + backs_.size() + front_regions_.size() + departures_.size();
}

std::size_t Scene::cached_bytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return evictable_bytes_ + permanent_bytes_;
}

bool Scene::slice_is_cached(int i, long k) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return slices_.count(CellKey{i, grid_.reduce(k)}) > 0;
}

std::size_t Scene::trim_caches(std::size_t max_bytes) const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (evictable_bytes_ + permanent_bytes_ <= max_bytes) return 0;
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
  collect(backs_);
  collect(front_regions_);
  collect(departures_);
  std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::size_t freed = 0;
  for (auto& [tick, erase] : entries) {
    if (evictable_bytes_ + permanent_bytes_ <= goal) break;
    const std::size_t bytes = erase();
    evictable_bytes_ -= bytes;
    freed += bytes;
  }
  return freed;
}

Vector Scene::offset(int i) const { return geometry::exact_point(landmarks_[i].shape.front()) - Point(0, 0); }

const InOut<PolygonSet>& Scene::prototype_slice(int c, long cell) const {
  return cached(prototype_slices_, std::pair<int, long>{c, cell}, [&] {
    InOut<PolygonSet> slice =
        registration::registration_slice(map_.sensor, prototypes_[c], grid_.cell(cell), tol_, margin_);
    count_permanent(slice);
    return slice;
  });
}

const PolygonSet& Scene::prototype_back(int c, long cell) const {
  return cached(prototype_backs_, std::pair<int, long>{c, cell}, [&] {
    PolygonSet back = strong_backprojection(prototype_slice(c, cell).inner, grid_.cell(cell), reach_);
    count_permanent(back);
    return back;
  });
}

const PolygonSet& Scene::prototype_front_region(int c, long cell) const {
  return cached(prototype_front_regions_, std::pair<int, long>{c, cell}, [&] {
    PolygonSet region =
        motion::front_region(prototype_slice(c, cell).inner, grid_.cell(cell), reach_, margin_);
    count_permanent(region);
    return region;
  });
}

const PolygonSet& Scene::prototype_departure(int c, long cell) const {
  return cached(prototype_departures_, std::pair<int, long>{c, cell}, [&] {
    const std::vector<long> cone = grid_.cone_cells(cell);
    PolygonSet dep = intersection_over_cone(
        cone, [&](long j) -> const PolygonSet& { return prototype_slice(c, j).inner; });
    count_permanent(dep);
    return dep;
  });
}

const InOut<PolygonSet>& Scene::slice(int i, long k) const {
  const long cell = grid_.reduce(k);
  return lru_cached(slices_, CellKey{i, cell}, [&] {
    if (point_class_[i] >= 0) {
      const InOut<PolygonSet>& p = prototype_slice(point_class_[i], cell);
      return InOut<PolygonSet>{geometry::translated(p.inner, offset(i)),
                               geometry::translated(p.outer, offset(i))};
    }
    return registration::registration_slice(map_.sensor, landmarks_[i], grid_.cell(cell), tol_, margin_);
  });
}

const InOut<PolygonSet>& Scene::projection(int i) const {
  return cached(projections_, i, [&] {
    InOut<PolygonSet> a2d = registration::projection_2d(map_.sensor, landmarks_[i], tol_, margin_);
    count_permanent(a2d);
    return a2d;
  });
}

std::array<double, 4> Scene::launch_box(int i) const {
  const Box& b = reach_boxes_[i];
  const double grow = map_.sensor.range_max_m;
  return {std::max(domain_[0], b[0] - grow), std::max(domain_[1], b[1] - grow),
          std::min(domain_[2], b[2] + grow), std::min(domain_[3], b[3] + grow)};
}

const std::vector<int>& Scene::leg_forbidden(int from, int to, const std::array<double, 4>& leg_box) const {
  return cached(leg_forbidden_, std::pair<int, int>{from, to}, [&] {
    std::vector<int> forbidden;
    for (int i = 0; i < landmark_count(); ++i)
      if (i != to && i != from && overlap(reach_boxes_[i], leg_box)) forbidden.push_back(i);
    return forbidden;
  });
}

const PolygonSet& Scene::goal_back(int i, long k) const {
  const long cell = grid_.reduce(k);
  return lru_cached(backs_, CellKey{i, cell}, [&] {
    // A point landmark's BACK is the translate of its class's; no clipping needed (the
    // link path intersects it with the departure region anyway).
    if (point_class_[i] >= 0) return geometry::translated(prototype_back(point_class_[i], cell), offset(i));
    // Clipping to the domain only removes points: still an inner set.
    return geometry::intersection(strong_backprojection(slice(i, cell).inner, grid_.cell(cell), reach_),
                                  box_set(domain_, 0));
  });
}

const PolygonSet& Scene::front_region(int i, long k) const {
  const long cell = grid_.reduce(k);
  return lru_cached(front_regions_, CellKey{i, cell}, [&] {
    if (point_class_[i] >= 0)
      return geometry::translated(prototype_front_region(point_class_[i], cell), offset(i));
    return motion::front_region(slice(i, cell).inner, grid_.cell(cell), reach_, margin_);
  });
}

const PolygonSet& Scene::departure(int i, long k, DepartureMethod method) const {
  if (method == DepartureMethod::TurnOnTheSpot) return projection(i).inner;
  const long cell = grid_.reduce(k);
  return lru_cached(departures_, CellKey{i, cell}, [&] {
    if (point_class_[i] >= 0)
      return geometry::translated(prototype_departure(point_class_[i], cell), offset(i));
    // Method 1: the departure landmark is seen at departure whatever the true heading.
    return intersection_over_cone(grid_.cone_cells(cell),
                                  [&](long j) -> const PolygonSet& { return slice(i, j).inner; });
  });
}

const std::vector<Vec2>& Scene::slice_hull(int i, long k) const {
  const long cell = grid_.reduce(k);
  return cached(slice_hulls_, std::pair<int, long>{i, cell}, [&] {
    const registration::HeadingCell c = grid_.cell(cell);
    const double half = map_.sensor.half_aperture_deg;
    const double lo = c.hi_deg.get_d() - half, hi = c.lo_deg.get_d() + half;  // P_in's bearings
    if (hi - lo > 180) return plain_hull(slice(i, cell).inner);
    if (hi <= lo) return ConvexRing();
    // P_in = B ⊕ (−S) (S ⊆ the annular sector of bearings [lo, hi]; a position error only
    // shrinks it): −S's hull holds the outer arc's cover and the inner arc's two ends (the
    // inner arc bulges away from the apex, inside that hull for an aperture ≤ 180°).
    std::vector<Vec2> reversed_sector = reversed_arc_cover(lo, hi, map_.sensor.range_max_m);
    const double rmin = map_.sensor.range_min_m;
    for (double phi : {lo * M_PI / 180, hi * M_PI / 180})
      reversed_sector.push_back({-rmin * std::cos(phi), -rmin * std::sin(phi)});
    return hull_of_sums(landmarks_[i].shape, reversed_sector, 0);
  });
}

const std::vector<Vec2>& Scene::outer_slice_hull(int i, long k) const {
  const long cell = grid_.reduce(k);
  return cached(outer_slice_hulls_, std::pair<int, long>{i, cell}, [&] {
    const registration::HeadingCell c = grid_.cell(cell);
    const double half = map_.sensor.half_aperture_deg;
    const double lo = c.lo_deg.get_d() - half, hi = c.hi_deg.get_d() + half;  // P_out's bearings
    if (hi - lo > 180) return plain_hull(slice(i, cell).outer);
    // P_out = B ⊕ (−S'), S' within the sector of bearings [lo, hi] out to Rmax plus the outer
    // arcs' excess (≤ 2·tol), dilated by the position error e: within hull(apex, outer arc
    // cover) ⊕ the square [−e', e']² (e' = e + 1 cm), summed with B's vertices.
    std::vector<Vec2> sector = reversed_arc_cover(lo, hi, map_.sensor.range_max_m + 2 * tol_);
    sector.push_back({0, 0});
    return hull_of_sums(landmarks_[i].shape, sector, landmarks_[i].position_error_m + 0.01);
  });
}

const std::vector<Vec2>& Scene::goal_back_hull(int i, long k) const {
  const long cell = grid_.reduce(k);
  return cached(back_hulls_, std::pair<int, long>{i, cell}, [&] {
    // BACK ⊆ Sweep(H, −u(φa)) ∩ Sweep(H, −u(φb)) (H the slice's hull, the sweeps as long as
    // the reach). Sweeping along directions a little INSIDE the cell (1e-6 rad) gives a
    // larger intersection, which absorbs the doubles' rounding: still a superset.
    const ConvexRing& h = slice_hull(i, cell);
    const registration::HeadingCell c = grid_.cell(cell);
    ConvexRing result;
    bool first = true;
    for (double phi : {c.lo_deg.get_d() * M_PI / 180 + 1e-6, c.hi_deg.get_d() * M_PI / 180 - 1e-6}) {
      std::vector<Vec2> points = h;
      for (const Vec2& p : h)
        points.push_back({p.x - reach_.length_m * std::cos(phi), p.y - reach_.length_m * std::sin(phi)});
      ConvexRing sweep = plain_hull_of(points);
      result = first ? sweep : clip(result, sweep);
      first = false;
    }
    return result;
  });
}

const std::vector<Vec2>& Scene::departure_hull(int i, long k, DepartureMethod method) const {
  const long key = method == DepartureMethod::TurnOnTheSpot ? -1 : grid_.reduce(k);
  return cached(departure_hulls_, std::pair<int, long>{i, key}, [&] {
    if (method == DepartureMethod::TurnOnTheSpot) {
      const Landmark& l = landmarks_[i];
      if (!l.is_point()) return plain_hull(projection(i).inner);
      // A2D of a point is within the disk of radius Rmax: a circumscribed 64-gon holds it.
      const double r = map_.sensor.range_max_m / std::cos(M_PI / 64) + 1e-6;
      ConvexRing ring;
      for (int s = 0; s < 64; ++s)
        ring.push_back(
            {l.shape[0].x + r * std::cos(2 * M_PI * s / 64), l.shape[0].y + r * std::sin(2 * M_PI * s / 64)});
      return ring;
    }
    // ⋂_j hull(P_in,j) is convex and holds every P_in,j's intersection, hence Dep's hull.
    const std::vector<long> cone = grid_.cone_cells(key);
    ConvexRing result = slice_hull(i, cone.front());
    for (std::size_t j = 1; j < cone.size() && result.size() >= 3; ++j)
      result = clip(result, slice_hull(i, cone[j]));
    return result;
  });
}

bool heading_may_link(const Scene& scene, std::optional<int> from, int to, long cell) {
  // Enclosing disks (centre, radius) of A2D_out(from) (or the start) and A2D_out(to).
  auto disk_of = [](const Box& b) {
    const double cx = (b[0] + b[2]) / 2, cy = (b[1] + b[3]) / 2;
    return std::array<double, 3>{cx, cy, std::hypot(b[2] - b[0], b[3] - b[1]) / 2};
  };
  const Box from_box =
      from ? scene.reach_box(*from)
           : merge(box_of(scene.start_outer()),
                   Box{CGAL::to_double(scene.start_point().x()), CGAL::to_double(scene.start_point().y()),
                       CGAL::to_double(scene.start_point().x()), CGAL::to_double(scene.start_point().y())});
  const auto f = disk_of(from_box);
  const auto t = disk_of(scene.reach_box(to));
  const double dx = t[0] - f[0], dy = t[1] - f[1], dist = std::hypot(dx, dy);
  const double alpha = scene.grid().heading_error_deg().get_d() * M_PI / 180;
  // Two courses 2α apart from x both meet the goal's disk (centre c, radius R) only if the
  // disk subtends at least 2α from x: |x − c| ≤ R / sin α. The departure points lie within
  // the first disk, so |x − c| ≥ dist − f[2].
  if (alpha > 0 && dist - f[2] > t[2] / std::sin(alpha) * (1 + 1e-9) + 1e-3) return false;
  // 1 mm and 1e-9 rad of slack: a wrongly kept heading costs time, a wrongly pruned one a link.
  const double reach = f[2] + t[2] + 1e-3;
  if (dist <= reach) return true;
  const double spread = std::asin(reach / dist) + 1e-9;
  const double centre = std::atan2(dy, dx);
  const double theta = scene.grid().commanded_deg(cell).get_d() * M_PI / 180;
  // Every course θd + δ, |δ| ≤ α, must point from some point of the first disk into the
  // second: in particular both extreme courses lie within `spread` of the centre line.
  for (double course : {theta - alpha, theta + alpha}) {
    const double off = std::remainder(course - centre, 2 * M_PI);
    if (std::fabs(off) > spread) return false;
  }
  return true;
}

namespace {

/// O_out for cell j: the outer slices of the forbidden landmarks and the obstacles, within
/// `box`. Points of O outside the box are never met by the trajectories that matter (they
/// run inside the box), so leaving them out is sound.
PolygonSet forbidden_in(const Scene& scene, const std::vector<int>& forbidden, long j, const Box& box) {
  std::vector<const PolygonSet*> parts;
  for (int i : forbidden) {
    if (!overlap(scene.reach_box(i), box)) continue;  // A2D_out ⊇ every slice
    const PolygonSet& o = scene.slice(i, j).outer;
    if (overlap(box_of(o), box)) parts.push_back(&o);
  }
  if (!scene.obstacles().is_empty()) parts.push_back(&scene.obstacles());
  if (parts.empty()) return PolygonSet();
  PolygonSet o_out = geometry::join_all(parts);
  o_out.intersection(box_set(box, 0));
  return o_out;
}

/// A convex superset, in doubles, of P_in ⊕ (−C ⊕ [−m, m]²) ⊇ front_region(to, j): the hull of
/// the sums of the inner slice's hull (a superset) and the vertices of a triangle holding the
/// cone C — directions 1e-6 rad outside the cell (the certified ones are within 1e-9 of it),
/// length enough for the far edge to lie beyond the certified cone's far vertices (which are
/// at most L / cos(w/2) · (1 + 1e-5) from the apex) — each grown to a square of half-side
/// m + 1 cm, far more than the doubles' rounding. For quick rejections only.
ConvexRing goal_wback_hull(const Scene& scene, int to, long j) {
  const registration::HeadingCell c = scene.grid().cell(j);
  const double lo = c.lo_deg.get_d() * M_PI / 180 - 1e-6, hi = c.hi_deg.get_d() * M_PI / 180 + 1e-6;
  const double half = (hi - lo) / 2;
  const double length = scene.reach().length_m / std::cos(half) / std::cos(half) * (1 + 1e-4) + 1;
  const std::vector<Vec2> reversed_cone = {{0, 0},
                                           {-length * std::cos(lo), -length * std::sin(lo)},
                                           {-length * std::cos(hi), -length * std::sin(hi)}};
  return hull_of_sums(scene.slice_hull(to, j), reversed_cone, scene.margin_m() + 0.01);
}

/// The link path: D = region ∩ ⋂_j G_j without materialising the G_j. Since G_j =
/// BACK_j \ WBACK(O_front_j), first intersect with every (cheap, convex-hull based) BACK_j,
/// then remove the shadows WBACK(O_front_j); stop as soon as nothing is left.
PolygonSet link_set(const Scene& scene, const LegQuery& q, const std::vector<long>& cells,
                    const std::vector<int>& forbidden, const PolygonSet& region) {
  const HeadingGrid& grid = scene.grid();
  // The region is often a cached departure set: the first intersection reads it in place
  // (an overlay into a new arrangement), so it is never copied.
  PolygonSet running;
  bool first = true;
  for (long j : cells) {
    const PolygonSet& back = scene.goal_back(q.to, j);
    if (!overlap(box_of(first ? region : running), box_of(back))) return PolygonSet();
    if (first)
      running = geometry::intersection(region, back);
    else
      running.intersection(back);
    first = false;
    if (running.is_empty()) return running;
  }
  if (first) running = region;
  for (long j : cells) {
    const PolygonSet& goal = scene.slice(q.to, j).inner;
    // The first-hit argument (see first_hit_set) only involves segments from a point of
    // `running` to a point of the goal: they stay in the hull of both, so only the parts of
    // O inside it matter. The exact clip is a box around it; the selection of the
    // landmarks whose O may meet it is done in doubles, with a metre of margin for the
    // rounding of the vertices.
    const Box box = merge(box_of(running), box_of(goal));
    const PolygonSet clip_box = box_set(Box{box[0] - 1, box[1] - 1, box[2] + 1, box[3] + 1}, 0);
    std::vector<Vec2> vertices;
    for (const PolygonSet* set : {static_cast<const PolygonSet*>(&running), &goal})
      for (const PlainPolygon& poly : geometry::to_plain(*set))
        vertices.insert(vertices.end(), poly.outer.begin(), poly.outer.end());
    const ConvexRing corridor = hull_of_sums({Vec2{0, 0}}, vertices, 1);
    const registration::HeadingCell cell = grid.cell(j);
    const PolygonSet& front_region = scene.front_region(q.to, j);
    const ConvexRing wback_hull = goal_wback_hull(scene, q.to, j);
    // The forbidden areas that may matter: those whose outer slice may meet the corridor
    // and WBACK(A) ⊕ Q (which holds `running`, inside BACK, and every shadow's source).
    std::vector<const PolygonSet*> areas;
    for (int i : forbidden) {
      if (!overlap(scene.reach_box(i), box)) continue;  // A2D_out ⊇ every slice
      if (clip(corridor, scene.outer_slice_hull(i, j)).empty()) continue;
      if (clip(scene.outer_slice_hull(i, j), wback_hull).empty()) continue;
      areas.push_back(&scene.slice(i, j).outer);
    }
    if (!scene.obstacles().is_empty()) areas.push_back(&scene.obstacles());
    // A start inside some O: met at t = 0 (first_hit_set's case 1). Only O near `running`
    // matters; one dilation for all of them.
    const PolygonSet around_running = box_set(box_of(running), 1);
    std::vector<PolygonSet> at_start;
    for (const PolygonSet* o : areas) {
      PolygonSet part = geometry::intersection(*o, around_running);
      if (!part.is_empty()) at_start.push_back(std::move(part));
    }
    if (!at_start.empty()) {
      running.difference(geometry::dilate_square(geometry::join_all(at_start), scene.margin_m()));
      if (running.is_empty()) return running;
    }
    // O in front of the goal (case 2): its shadow, dilated by the margin, one area at a time
    // (a Minkowski sum distributes over a union), so the work stops once nothing is left.
    for (const PolygonSet* o : areas) {
      PolygonSet front = geometry::intersection(*o, clip_box);
      if (front.is_empty()) continue;
      front.intersection(front_region);
      if (front.is_empty()) continue;
      running.difference(weak_backprojection(front, cell, scene.reach(), scene.margin_m()));
      if (running.is_empty()) return running;
    }
  }
  return running;
}

}  // namespace

double link_area_bound(const Scene& scene, const LegQuery& q) {
  // hull(Dep) ∩ ⋂_j hull(BACK_j) ⊇ D, all convex and in doubles. When it has no area, D
  // has none either (up to rounding: only a link of ~1e-9 m² can be lost that way).
  ConvexRing rest;
  if (q.from) {
    rest = scene.departure_hull(*q.from, q.cell, q.method);
  } else if (q.launch_box) {
    const Box& b = *q.launch_box;
    rest = {{b[0], b[1]}, {b[2], b[1]}, {b[2], b[3]}, {b[0], b[3]}};
  } else {
    const Point s = scene.start_point();
    Box b = merge(box_of(scene.start_outer()), Box{CGAL::to_double(s.x()), CGAL::to_double(s.y()),
                                                   CGAL::to_double(s.x()), CGAL::to_double(s.y())});
    rest = {{b[0] - 1, b[1] - 1}, {b[2] + 1, b[1] - 1}, {b[2] + 1, b[3] + 1}, {b[0] - 1, b[3] + 1}};
  }
  for (long j : scene.grid().cone_cells(q.cell)) {
    rest = clip(rest, scene.goal_back_hull(q.to, j));
    if (rest.size() < 3) return 0;
  }
  const double area = ring_area(rest);
  return area < 1e-9 ? 0 : area;
}

LegSets compute_leg(const Scene& scene, const LegQuery& q) {
  LegSets out;
  const HeadingGrid& grid = scene.grid();
  const std::vector<long> cells = grid.cone_cells(q.cell);
  const double r = q.relocation_error_m;

  // The leg box: every trajectory point before the goal's detection lies on a segment
  // from a departure point to a point of the goal's slices, so within the hull of the
  // departure region and the goal's A2D_out — inside this box. Landmarks and obstacles
  // that stay outside it can never be met first.
  const Box to_box = scene.reach_box(q.to);
  const Point s = scene.start_point();
  const Box start_box = merge(
      box_of(scene.start_outer()),
      Box{CGAL::to_double(s.x()), CGAL::to_double(s.y()), CGAL::to_double(s.x()), CGAL::to_double(s.y())});
  Box leg_box;
  if (q.from)
    leg_box = merge(scene.reach_box(*q.from), to_box);
  else if (q.launch_box)
    leg_box = merge(*q.launch_box, to_box);
  else if (q.keep_layers)
    leg_box = scene.domain();
  else
    leg_box = merge(start_box, to_box);

  if (q.keep_layers && !q.from) {
    for (int i = 0; i < scene.landmark_count(); ++i)
      if (i != q.to && overlap(scene.reach_box(i), leg_box)) out.forbidden_landmarks.push_back(i);
  } else {
    // Cached per (from, to): −1 is the map's start, −2 the launch box of `to`.
    out.forbidden_landmarks = scene.leg_forbidden(q.from ? *q.from : (q.launch_box ? -2 : -1), q.to, leg_box);
  }
  // A reference into the Scene's cache (no trimming happens during a leg): copied into
  // out.dep only for the layers.
  const PolygonSet* dep = nullptr;
  if (q.from) {
    dep = &scene.departure(*q.from, q.cell, q.method);
    if (dep->is_empty()) return out;
    if (q.keep_layers) out.dep = *dep;
  }

  if (!q.keep_layers) {
    // Only the link is wanted: work inside the departure set (or around the start). With a
    // relocation error, BACKF is needed a little beyond Dep to be eroded (r plus a metre).
    if (link_area_bound(scene, q) <= 0) return out;
    PolygonSet box_region;
    if (q.launch_box)
      box_region = box_set(*q.launch_box, 0);
    else if (!q.from)
      box_region = box_set(start_box, 1);
    else if (r > 0)
      box_region = box_set(box_of(*dep), r + 1);
    const PolygonSet& region = q.from && r <= 0 ? *dep : box_region;
    PolygonSet link = link_set(scene, q, cells, out.forbidden_landmarks, region);
    if (q.from) {
      PolygonSet d = r > 0 ? geometry::intersection(*dep, geometry::erode_inner(link, r, scene.tol_m()))
                           : std::move(link);
      // A guarantee is read a margin inside its exact set, never on its boundary.
      out.departure = geometry::erode_square(d, scene.margin_m());
    } else {
      out.backf = std::move(link);
    }
  } else {
    // Every layer, for figures: the full G_j within the leg box.
    const PolygonSet region_box = box_set(leg_box, r + 1);
    PolygonSet running = region_box;
    bool first_cell = true;
    for (long j : cells) {
      const registration::HeadingCell cell = grid.cell(j);
      const PolygonSet& goal = scene.slice(q.to, j).inner;
      const PolygonSet o_out = forbidden_in(scene, out.forbidden_landmarks, j, leg_box);
      running =
          geometry::intersection(running, first_hit_set(goal, o_out, cell, scene.reach(), scene.margin_m()));
      const PolygonSet back =
          geometry::intersection(strong_backprojection(goal, cell, scene.reach()), region_box);
      out.back = first_cell ? back : geometry::intersection(out.back, back);
      const PolygonSet front =
          geometry::intersection(o_out, front_region(goal, cell, scene.reach(), scene.margin_m()));
      out.wback = geometry::join(
          out.wback, geometry::intersection(weak_backprojection(front, cell, scene.reach(), scene.margin_m()),
                                            region_box));
      out.forbidden = geometry::join(out.forbidden, o_out);
      first_cell = false;
    }
    out.backf = running;
    if (q.from) {
      const PolygonSet target = r > 0 ? geometry::erode_inner(out.backf, r, scene.tol_m()) : out.backf;
      out.departure = geometry::erode_square(geometry::intersection(out.dep, target), scene.margin_m());
    }
  }
  if (!q.from) {
    // Never on BACKF's boundary: the start grown by the margin must lie in it.
    out.start_inside = geometry::is_subset(scene.start_guard(), out.backf);
  }
  return out;
}

}  // namespace revisit::motion
