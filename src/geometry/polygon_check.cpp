// geometry::polygon_problem apart from the rest of polygon_ops.cpp: the map reader needs only
// it, and so its fuzz target (tests/fuzz) compiles this file, not the Minkowski sums and
// boolean operations.
#include <cmath>
#include <string>

#include "revisit/geometry/polygon_ops.h"

namespace revisit::geometry {

std::optional<std::string> polygon_problem(const std::vector<Vec2>& vertices) {
  if (vertices.size() < 3)
    return "a polygon needs at least 3 vertices (got " + std::to_string(vertices.size()) + ")";
  for (const Vec2& v : vertices)
    if (!std::isfinite(v.x) || !std::isfinite(v.y)) return "a vertex is not a finite number";
  Polygon polygon;
  for (const Vec2& v : vertices) polygon.push_back(Point(FT(v.x), FT(v.y)));
  for (std::size_t i = 0; i < vertices.size(); ++i)
    for (std::size_t j = i + 1; j < vertices.size(); ++j)
      if (polygon[i] == polygon[j])
        return "vertices " + std::to_string(i) + " and " + std::to_string(j) +
               " are the same point (remove the repeat; do not close the ring)";
  if (!polygon.is_simple()) return "the polygon intersects itself (edges cross or touch)";
  if (polygon.area() == 0) return "the polygon has zero area";
  return std::nullopt;
}

}  // namespace revisit::geometry
