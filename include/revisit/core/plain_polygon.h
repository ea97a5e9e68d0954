// revisit::PlainPolygon — a polygon with holes in doubles, for writers and CGAL-free modules.
// Never used to decide anything certified: exact sets live in PolygonSet (core/kernel.h).
#pragma once

#include <vector>

#include "revisit/core/map.h"

namespace revisit {

/// A polygon with holes in local metres: counter-clockwise `outer`, clockwise `holes`
/// (RFC 7946 winding). Rings are open (the first vertex is not repeated).
struct PlainPolygon {
  std::vector<Vec2> outer;
  std::vector<std::vector<Vec2>> holes;
};

/// A set of disjoint polygons with holes (a GeoJSON MultiPolygon).
using PlainPolygonSet = std::vector<PlainPolygon>;

}  // namespace revisit
