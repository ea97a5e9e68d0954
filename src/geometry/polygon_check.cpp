// geometry::polygon_problem apart from the rest of polygon_ops.cpp: the map reader needs only
// it, and so its fuzz target (tests/fuzz) compiles this file, not the Minkowski sums and
// boolean operations.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Interval_nt.h>
#include <CGAL/Polygon_2.h>

#include "revisit/geometry/polygon_ops.h"

namespace revisit::geometry {

std::optional<std::string> polygon_problem(const std::vector<Vec2>& vertices) {
  if (vertices.size() < 3)
    return "a polygon needs at least 3 vertices (got " + std::to_string(vertices.size()) + ")";
  for (const Vec2& v : vertices)
    if (!std::isfinite(v.x) || !std::isfinite(v.y)) return "a vertex is not a finite number";
  // Repeats, by sorting (doubles compare exactly, and FT(double) is the same number): every
  // written set's rings pass here, and the pairwise test was quadratic in their length.
  std::vector<std::size_t> order(vertices.size());
  std::iota(order.begin(), order.end(), 0);
  auto key = [&](std::size_t i) { return std::pair(vertices[i].x, vertices[i].y); };
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
  for (std::size_t k = 1; k < order.size(); ++k)
    if (key(order[k - 1]) == key(order[k])) {
      const auto [i, j] = std::minmax(order[k - 1], order[k]);
      return "vertices " + std::to_string(i) + " and " + std::to_string(j) +
             " are the same point (remove the repeat; do not close the ring)";
    }
  // Predicates only, so the kernel of exact predicates on the doubles themselves: the same
  // answers as the lazy exact kernel without a lazy node per point (every written set's rings
  // pass here: 2.8 % of a launch region, its comparisons copying lazy handles; now 0.9 %).
  using Fast = CGAL::Exact_predicates_inexact_constructions_kernel;
  CGAL::Polygon_2<Fast> polygon;
  for (const Vec2& v : vertices) polygon.push_back(Fast::Point_2(v.x, v.y));
  if (!polygon.is_simple()) return "the polygon intersects itself (edges cross or touch)";
  // Zero area (CGAL's test passes a ring that runs to and fro along one line): twice the
  // signed area in intervals, and exactly only when they cannot tell it from 0.
  CGAL::Interval_nt<> twice_area = 0;
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const Vec2 &a = vertices[i], &b = vertices[(i + 1) % vertices.size()];
    twice_area += CGAL::Interval_nt<>(a.x) * b.y - CGAL::Interval_nt<>(b.x) * a.y;
  }
  if (twice_area.do_overlap(0)) {
    Polygon exact;
    for (const Vec2& v : vertices) exact.push_back(Point(FT(v.x), FT(v.y)));
    if (exact.area() == 0) return "the polygon has zero area";
  }
  return std::nullopt;
}

}  // namespace revisit::geometry
