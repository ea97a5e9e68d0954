#include "revisit/motion/bounds.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "memo.h"
#include "plain_bounds.h"
#include "revisit/motion/leg.h"
#include "revisit/motion/scene.h"

namespace revisit::motion {

using namespace detail;

Bounds::Bounds(const Scene& scene) : scene_(scene) {
  // Every slice and A2D of a landmark lies within Rmax + e of it, up to the outer arcs'
  // excess (≤ tol for the sector, ≤ tol more for the dilation by e) and the grid rounding:
  // a margin of 2·tol + 1 cm on top covers them.
  const Map& map = scene.map();
  for (int i = 0; i < scene.landmark_count(); ++i) {
    const Landmark& l = scene.landmark(i);
    Box b = Box::empty();
    for (const Vec2& v : l.shape)
      b.extend(v.x, v.y, map.sensor.range_max_m + l.position_error_m + 2 * scene.tol_m() + 0.01);
    reach_boxes_.push_back(b);
  }
}

Bounds::~Bounds() = default;

template <class Key, class Value, class Compute>
const Value& Bounds::cached(std::map<Key, std::unique_ptr<Value>>& cache, const Key& key,
                            Compute compute) const {
  return detail::memoized(mutex_, cache, key, compute);
}

Box Bounds::launch_box(int i) const {
  const Box& b = reach_boxes_[i];
  const double grow = scene_.map().sensor.range_max_m;
  return Box::corners(
      std::max(scene_.domain().xmin, b.xmin - grow), std::max(scene_.domain().ymin, b.ymin - grow),
      std::min(scene_.domain().xmax, b.xmax + grow), std::min(scene_.domain().ymax, b.ymax + grow));
}

const std::vector<int>& Bounds::leg_forbidden(std::optional<int> from, int to, const Box& leg_box) const {
  const LegKey key{from, to, {leg_box.xmin, leg_box.xmax, leg_box.ymin, leg_box.ymax}};
  return cached(leg_forbidden_, key, [&] {
    std::vector<int> forbidden;
    for (int i = 0; i < scene_.landmark_count(); ++i)
      if (i != to && i != from && overlap(reach_boxes_[i], leg_box)) forbidden.push_back(i);
    return forbidden;
  });
}

namespace {

CourseCell key_of(const HeadingGrid& grid, const CellSpan& span) {
  return grid.reduce(CourseCell{span.first, 1, span});
}

}  // namespace

const std::vector<Vec2>& Bounds::slice_hull(int i, const CellSpan& span) const {
  const CourseCell key = key_of(scene_.grid(), span);
  return cached(slice_hulls_, CellKey{i, key}, [&] {
    const registration::HeadingCell c = scene_.grid().span(key.sensor);
    const double half = scene_.map().sensor.half_aperture_deg;
    const double lo = c.hi_deg.get_d() - half, hi = c.lo_deg.get_d() + half;  // P_in's bearings
    if (hi - lo > 180) return plain_hull(scene_.sets().slice(i, key.sensor).inner);
    if (hi <= lo) return ConvexRing();
    // P_in = B ⊕ (−S) (S ⊆ the annular sector of bearings [lo, hi]; a position error only
    // shrinks it): −S's hull holds the outer arc's cover and the inner arc's two ends (the
    // inner arc bulges away from the apex, inside that hull for an aperture ≤ 180°).
    std::vector<Vec2> reversed_sector = reversed_arc_cover(lo, hi, scene_.map().sensor.range_max_m);
    const double rmin = scene_.map().sensor.range_min_m;
    for (double phi : {lo * M_PI / 180, hi * M_PI / 180})
      reversed_sector.push_back({-rmin * std::cos(phi), -rmin * std::sin(phi)});
    return hull_of_sums(scene_.landmark(i).shape, reversed_sector, 0);
  });
}

const std::vector<Vec2>& Bounds::outer_slice_hull(int i, const CellSpan& span) const {
  const CourseCell key = key_of(scene_.grid(), span);
  return cached(outer_slice_hulls_, CellKey{i, key}, [&] {
    const registration::HeadingCell c = scene_.grid().span(key.sensor);
    const double half = scene_.map().sensor.half_aperture_deg;
    const double lo = c.lo_deg.get_d() - half, hi = c.hi_deg.get_d() + half;  // P_out's bearings
    if (hi - lo > 180) return plain_hull(scene_.sets().slice(i, key.sensor).outer);
    // P_out = B ⊕ (−S'), S' within the sector of bearings [lo, hi] out to Rmax plus the outer
    // arcs' excess (≤ 2·tol), dilated by the position error e: within hull(apex, outer arc
    // cover) ⊕ the square [−e', e']² (e' = e + 1 cm), summed with B's vertices.
    std::vector<Vec2> sector =
        reversed_arc_cover(lo, hi, scene_.map().sensor.range_max_m + 2 * scene_.tol_m());
    sector.push_back({0, 0});
    return hull_of_sums(scene_.landmark(i).shape, sector, scene_.landmark(i).position_error_m + 0.01);
  });
}

const std::vector<Vec2>& Bounds::goal_back_hull(int i, const CourseCell& k) const {
  const CourseCell cell = scene_.grid().reduce(k);
  return cached(back_hulls_, CellKey{i, cell}, [&] {
    // BACK ⊆ Sweep(H, −u(φa)) ∩ Sweep(H, −u(φb)) (H the slice's hull, the sweeps as long as
    // the reach). Sweeping along directions a little INSIDE the cell (1e-6 rad) gives a
    // larger intersection, which absorbs the doubles' rounding: still a superset.
    const ConvexRing& h = slice_hull(i, cell.sensor);
    const registration::HeadingCell c = scene_.grid().courses(cell);
    ConvexRing result;
    bool first = true;
    for (double phi : {c.lo_deg.get_d() * M_PI / 180 + 1e-6, c.hi_deg.get_d() * M_PI / 180 - 1e-6}) {
      std::vector<Vec2> points = h;
      for (const Vec2& p : h)
        points.push_back(
            {p.x - scene_.reach().length_m * std::cos(phi), p.y - scene_.reach().length_m * std::sin(phi)});
      ConvexRing sweep = plain_hull_of(points);
      result = first ? sweep : clip(result, sweep);
      first = false;
    }
    return result;
  });
}

const std::vector<Vec2>& Bounds::departure_hull(int i, long k, DepartureMethod method) const {
  const long key = method == DepartureMethod::TurnOnTheSpot ? -1 : scene_.grid().reduce(k);
  return cached(departure_hulls_, std::pair<int, long>{i, key}, [&] {
    if (method == DepartureMethod::TurnOnTheSpot) {
      const Landmark& l = scene_.landmark(i);
      if (!l.is_point()) return plain_hull(scene_.sets().projection(i).inner);
      // A2D of a point is within the disk of radius Rmax: a circumscribed 64-gon holds it.
      const double r = scene_.map().sensor.range_max_m / std::cos(M_PI / 64) + 1e-6;
      ConvexRing ring;
      for (int s = 0; s < 64; ++s)
        ring.push_back(
            {l.shape[0].x + r * std::cos(2 * M_PI * s / 64), l.shape[0].y + r * std::sin(2 * M_PI * s / 64)});
      return ring;
    }
    // ⋂_j hull(P_in,j) is convex and holds every P_in,j's intersection, hence Dep's hull.
    const std::vector<long> cone = scene_.grid().cone_cells(key);
    ConvexRing result = slice_hull(i, cone.front());
    for (std::size_t j = 1; j < cone.size() && result.size() >= 3; ++j)
      result = clip(result, slice_hull(i, cone[j]));
    return result;
  });
}

/// A convex superset, in doubles, of X ⊕ (−C ⊕ [−m, m]²) for the convex superset `hull` of X:
/// the hull of the sums of `hull` and the vertices of a triangle holding the cone C of cell
/// j — directions 1e-6 rad outside the cell (the certified ones are within 1e-9 of it),
/// length enough for the far edge to lie beyond the certified cone's far vertices (which are
/// at most L / cos(w/2) · (1 + 1e-5) from the apex) — each grown to a square of half-side
/// m + 1 cm, far more than the doubles' rounding. For quick rejections only.
std::vector<Vec2> Bounds::wback_hull_of(const std::vector<Vec2>& hull,
                                        const registration::HeadingCell& c) const {
  const double lo = c.lo_deg.get_d() * M_PI / 180 - 1e-6, hi = c.hi_deg.get_d() * M_PI / 180 + 1e-6;
  const double half = (hi - lo) / 2;
  const double length = scene_.reach().length_m / std::cos(half) / std::cos(half) * (1 + 1e-4) + 1;
  const std::vector<Vec2> reversed_cone = {{0, 0},
                                           {-length * std::cos(lo), -length * std::sin(lo)},
                                           {-length * std::cos(hi), -length * std::sin(hi)}};
  return hull_of_sums(hull, reversed_cone, scene_.margin_m() + 0.01);
}

const std::vector<Vec2>& Bounds::seen_core(int i, const CellSpan& span) const {
  const CourseCell key = key_of(scene_.grid(), span);
  return cached(seen_cores_, CellKey{i, key}, [&] {
    // A start p with l ∈ p + S(θ), for a charted point l of the landmark (where it may truly
    // be, whatever its position error) and a heading θ of the cell, may see it at t = 0. So
    // the reversed footprint l − S(θ) — the annular sector of bearings θ + π ± h and radii
    // [rmin, rmax] around l — lies in the starts that may see it, hence in the outer
    // seen_at_start(i, k). Its convex core (h < 90°), a centimetre (and 1e-4 rad) inside: the
    // two radii, the outer arc's chords and the chord that passes rmin + 1 cm from l,
    // counter-clockwise.
    const Sensor& sensor = scene_.map().sensor;
    const double h = sensor.half_aperture_deg * M_PI / 180 - 1e-4;
    const double inner = (sensor.range_min_m + 0.01) / std::cos(h), outer = sensor.range_max_m - 0.01;
    std::vector<Vec2> core;
    if (!(h > 0 && h < M_PI / 2 - 1e-3 && inner < outer)) return core;
    const registration::HeadingCell c = scene_.grid().span(key.sensor);
    const double back = (c.lo_deg.get_d() + c.hi_deg.get_d()) / 2 * M_PI / 180 + M_PI;
    const Vec2 l = scene_.landmark(i).shape.front();
    auto at = [&](double r, double phi) { return Vec2{l.x + r * std::cos(phi), l.y + r * std::sin(phi)}; };
    constexpr int kArcChords = 16;
    core.push_back(at(inner, back - h));
    for (int n = 0; n <= kArcChords; ++n) core.push_back(at(outer, back - h + 2 * h * n / kArcChords));
    core.push_back(at(inner, back + h));
    return core;
  });
}

std::vector<Vec2> Bounds::goal_wback_hull(int to, const CourseCell& c) const {
  return wback_hull_of(slice_hull(to, c.sensor), scene_.grid().courses(c));
}

const std::vector<Vec2>& Bounds::shadow_hull(int i, const CourseCell& k) const {
  const CourseCell cell = scene_.grid().reduce(k);
  return cached(shadow_hulls_, CellKey{i, cell},
                [&] { return wback_hull_of(outer_slice_hull(i, cell.sensor), scene_.grid().courses(cell)); });
}

bool heading_may_link(const Scene& scene, std::optional<int> from, int to, long cell) {
  // Enclosing disks (centre, radius) of A2D_out(from) (or the start) and A2D_out(to).
  auto disk_of = [](const Box& b) {
    const double cx = (b.xmin + b.xmax) / 2, cy = (b.ymin + b.ymax) / 2;
    return std::array<double, 3>{cx, cy, std::hypot(b.xmax - b.xmin, b.ymax - b.ymin) / 2};
  };
  const Box from_box = from ? scene.bounds().reach_box(*from) : scene.start_box();
  const auto f = disk_of(from_box);
  const auto t = disk_of(scene.bounds().reach_box(to));
  const double dx = t[0] - f[0], dy = t[1] - f[1], dist = std::hypot(dx, dy);
  // The courses spread over θd ± (α + β) in a current (β the drift angle, rounded down here: a
  // wider cone would prune more, and this is a necessary condition).
  const double alpha = (scene.grid().heading_error_deg().get_d() +
                        std::max(0.0, scene.map().motion.drift_deg() * (1 - 1e-9) - 1e-9)) *
                       M_PI / 180;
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

/// hull(Dep) ∩ ⋂_j hull(BACK_j) ⊇ D, all convex and in doubles (empty when it has no area).
ConvexRing link_hull(const Scene& scene, const LegQuery& q) {
  ConvexRing rest;
  if (q.from) {
    rest = scene.bounds().departure_hull(*q.from, q.cell, q.method);
  } else if (q.launch_box) {
    const Box& b = *q.launch_box;
    rest = {{b.xmin, b.ymin}, {b.xmax, b.ymin}, {b.xmax, b.ymax}, {b.xmin, b.ymax}};
  } else {
    const Box& b = scene.start_box();
    rest = {{b.xmin - 1, b.ymin - 1},
            {b.xmax + 1, b.ymin - 1},
            {b.xmax + 1, b.ymax + 1},
            {b.xmin - 1, b.ymax + 1}};
  }
  for (const CourseCell& c : scene.grid().course_cells(q.cell)) {
    rest = clip(rest, scene.bounds().goal_back_hull(q.to, c));
    if (rest.size() < 3) return ConvexRing();
  }
  return rest;
}

}  // namespace

double link_area_bound(const Scene& scene, const LegQuery& q) {
  // When the hull has no area, D has none either (up to rounding: only a link of ~1e-9 m²
  // can be lost that way).
  const double area = ring_area(link_hull(scene, q));
  return area < 1e-9 ? 0 : area;
}

double link_radius_bound(const Scene& scene, const LegQuery& q) {
  const ConvexRing hull = link_hull(scene, q);
  const double area = ring_area(hull);
  if (area < 1e-9) return 0;
  double perimeter = 0;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Vec2 a = hull[i], b = hull[(i + 1) % hull.size()];
    perimeter += std::hypot(b.x - a.x, b.y - a.y);
  }
  return 2 * area / perimeter * (1 + 1e-6);
}

double link_area_bound_less_starts(const Scene& scene, const LegQuery& q, const std::vector<int>& forbidden) {
  const ConvexRing hull = link_hull(scene, q);
  const double area = ring_area(hull);
  if (area < 1e-9) return 0;
  // D misses every seen_core of a forbidden landmark over a cell of the cone (link_set takes
  // every start that may see one out of D), so area(D) ≤ area(hull) − area(hull ∩ core) for
  // each. The cores lie a centimetre inside what they stand for, far more than the rounding
  // of these doubles, so the cut is never too large.
  const Box box = box_of(hull);
  double cut = 0;
  for (const CourseCell& c : scene.grid().course_cells(q.cell))
    for (int i : forbidden) {
      if (!overlap(scene.bounds().reach_box(i), box)) continue;
      const ConvexRing& core = scene.bounds().seen_core(i, c.sensor);
      if (core.size() < 3 || !overlap(box_of(core), box)) continue;
      cut = std::max(cut, ring_area(clip(hull, core)));
    }
  const double left = area - cut;
  return left < 1e-9 ? 0 : left;
}

}  // namespace revisit::motion
