// revisit plain geometry — areas, centroids and point-in-polygon tests on doubles, the one
// copy for every module (the simulator, the writers, the reports, the CLI). No CGAL, and never
// used to decide anything certified: exact sets and their predicates live in geometry/.
//
// The arithmetic of each function is fixed on purpose (plans, layers and simulations write
// values computed from it): change it and the pinned outputs (tests/test_pins.cpp) change.
#pragma once

#include <vector>

#include "revisit/core/map.h"
#include "revisit/core/plain_polygon.h"

namespace revisit {

/// Signed area of an open ring (square metres; positive counter-clockwise): the shoelace sum
/// Σ x_i·y_{i+1} − x_{i+1}·y_i about the frame's origin, halved.
double signed_ring_area(const std::vector<Vec2>& ring);

/// Area of an open ring of any orientation: |signed_ring_area(ring)|, square metres.
double ring_area(const std::vector<Vec2>& ring);

/// Area of a polygon with holes: ring_area(outer), minus each hole's in turn, square metres.
double polygon_area(const PlainPolygon& polygon);

/// Twice the signed area of an open ring (positive counter-clockwise), summed relative to its
/// first vertex by trapezoids: its sign is the ring's winding, well conditioned even for
/// lon/lat rings (tiny differences of large numbers), where the sum about the origin is not.
double twice_signed_area(const std::vector<Vec2>& ring);

/// Centre of a landmark's shape: the point itself, or the area centroid of the open ring
/// (shoelace about the frame's origin).
Vec2 centroid(const std::vector<Vec2>& shape);

/// True if p lies in the closed polygon given by its open ring (any orientation): a point on
/// an edge is inside. Crossing number; false for fewer than 3 vertices.
bool in_ring(const std::vector<Vec2>& ring, const Vec2& p);

/// Distance from p to the segment ab, and the segment's point nearest to p.
double segment_point_distance(const Vec2& a, const Vec2& b, const Vec2& p, Vec2* closest = nullptr);

/// True if p lies in the outer ring (closed) and in no hole (a point on a hole's edge is left
/// out).
bool in_polygon(const PlainPolygon& polygon, const Vec2& p);

}  // namespace revisit
