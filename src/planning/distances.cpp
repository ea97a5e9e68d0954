#include "distances.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "revisit/core/plain_geometry.h"
#include "revisit/geometry/polygon_ops.h"
#include "revisit/geometry/shapes.h"

namespace revisit::planning::detail {
namespace {

std::vector<Vec2> vertices_of(const PlainPolygonSet& set) {
  std::vector<Vec2> v;
  for (const PlainPolygon& p : set) v.insert(v.end(), p.outer.begin(), p.outer.end());
  return v;
}

}  // namespace

double min_distance(const PolygonSet& a, const PolygonSet& b) {
  if (!geometry::intersection(a, b).is_empty()) return 0;
  const PlainPolygonSet pa = geometry::to_plain(a), pb = geometry::to_plain(b);
  double best = std::numeric_limits<double>::infinity();
  auto rings = [](const PlainPolygonSet& s) {
    std::vector<std::vector<Vec2>> r;
    for (const PlainPolygon& p : s) {
      r.push_back(p.outer);
      r.insert(r.end(), p.holes.begin(), p.holes.end());
    }
    return r;
  };
  // Between disjoint polygons the closest pair has a vertex of one of them.
  for (const auto& [x, y] : {std::pair{rings(pa), rings(pb)}, std::pair{rings(pb), rings(pa)}})
    for (const auto& rx : x)
      for (const Vec2& v : rx)
        for (const auto& ry : y)
          for (std::size_t i = 0; i < ry.size(); ++i)
            best = std::min(best, segment_point_distance(ry[i], ry[(i + 1) % ry.size()], v));
  return best;
}

std::array<double, 2> distance_bounds(const motion::Scene& scene, const PolygonSet& from_set, int to,
                                      long cell) {
  std::vector<PolygonSet> inner, outer;
  for (const motion::CourseCell& c : scene.grid().course_cells(cell)) {
    inner.push_back(scene.sets().slice(to, c.sensor).inner);
    outer.push_back(scene.sets().slice(to, c.sensor).outer);
  }
  // At the latest when the course enters the goal's inner slice of its sensor span: within the
  // farthest pair of vertices of the departure region and of the inner slices' hull.
  const std::vector<Vec2> d = vertices_of(geometry::to_plain(from_set));
  const Polygon hull = geometry::convex_hull(geometry::join_all(inner));
  double far = 0;
  for (const Vec2& p : d)
    for (const Point& q : hull.vertices())
      far = std::max(far, std::hypot(p.x - CGAL::to_double(q.x()), p.y - CGAL::to_double(q.y())));
  if (scene.reach().bounded) far = std::min(far, scene.reach().length_m);
  // Not before it enters an outer slice.
  return {min_distance(from_set, geometry::join_all(outer)), far};
}

PolygonSet leg_start_region(const motion::Scene& scene, std::optional<int> departure_landmark,
                            const InnerSet& departure, const Vec2& departure_point, double clearance_m,
                            double relocation_error_m) {
  if (!departure_landmark) {
    if (!scene.start_outer()->is_empty()) return scene.start_outer();
    const Point s = scene.start_point();
    return PolygonSet(geometry::box_polygon(s.x(), s.y(), s.x() + FT(1e-6), s.y() + FT(1e-6)));
  }
  if (relocation_error_m <= 0 || !(clearance_m > 0)) return departure;
  // The tangent polygon holds the disk (outer).
  return PolygonSet(
      geometry::disk(geometry::exact_point(departure_point), clearance_m, scene.tol_m()).outer.get());
}

LegTimes leg_times(const motion::Scene& scene, const PolygonSet& from_set, int to, long cell) {
  const double slowest = scene.map().motion.slowest_ground_speed_mps(),
               fastest = scene.map().motion.fastest_ground_speed_mps();
  // Bounds rounded outward to a millimetre and a millisecond: still bounds, and the last
  // bits of the doubles they come from (which may depend on earlier exact work) vanish.
  // distance_bounds works on the sets' vertices rounded to the nearest doubles, in doubles:
  // off by about 1e-12 m at 10 km, so each bound is first moved outward by a nanometre, far
  // above that, lest a bound within the rounding of a millimetre step round the wrong way.
  constexpr double kRounding_m = 1e-9;
  const std::array<double, 2> d = distance_bounds(scene, from_set, to, cell);
  LegTimes t;
  t.distance_m = {std::max(0.0, std::floor((d[0] - kRounding_m) * 1e3) / 1e3),
                  std::ceil((d[1] + kRounding_m) * 1e3) / 1e3};
  t.duration_s = {std::floor(t.distance_m[0] / fastest * 1e3) / 1e3,
                  std::ceil(t.distance_m[1] / slowest * 1e3) / 1e3};
  return t;
}

}  // namespace revisit::planning::detail
