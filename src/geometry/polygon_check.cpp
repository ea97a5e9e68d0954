// geometry::polygon_problem apart from the rest of polygon_ops.cpp: the map reader needs only
// it, and so its fuzz target (tests/fuzz) compiles this file, not the Minkowski sums and
// boolean operations.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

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
  Polygon polygon;
  for (const Vec2& v : vertices) polygon.push_back(Point(FT(v.x), FT(v.y)));
  if (!polygon.is_simple()) return "the polygon intersects itself (edges cross or touch)";
  if (polygon.area() == 0) return "the polygon has zero area";
  return std::nullopt;
}

}  // namespace revisit::geometry
