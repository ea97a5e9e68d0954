// Double-precision boxes and convex rings for the motion module's sound prefilters (private
// to src/motion). Every use only rejects work whose exact answer is certainly empty, with the
// rounding slack stated at the use; none of them decides a guarantee.
#pragma once

#include <array>
#include <cmath>
#include <vector>

#include "revisit/core/box.h"
#include "revisit/core/kernel.h"
#include "revisit/core/plain_polygon.h"

namespace revisit::motion::detail {

/// The bounding box of an exact set (Box::empty() for an empty one).
Box box_of(const PolygonSet& set);
/// The exact box b grown by `margin` on every side.
PolygonSet box_set(const Box& b, double margin);

/// A convex polygon in doubles, counter-clockwise: only for quick rejections.
using ConvexRing = std::vector<Vec2>;

/// Convex hull (Andrew's monotone chain) of points.
ConvexRing plain_hull_of(std::vector<Vec2> p);
/// The outer rings' vertices of an exact set, in doubles (nearest): for hulls grown by far
/// more than the rounding.
std::vector<Vec2> plain_vertices(const PolygonSet& set);
/// Convex hull of an exact set's vertices, in doubles.
ConvexRing plain_hull(const PolygonSet& set);
/// Points whose convex hull holds the arc of radius r over bearings [lo, hi] (degrees, at
/// most 180° apart) reflected through the origin, as −S is.
std::vector<Vec2> reversed_arc_cover(double lo, double hi, double r);
/// hull(shape ⊕ points ⊕ [−m, m]²): the pairwise sums of a landmark's vertices and the
/// points (each grown to a square of half-side m when m > 0).
ConvexRing hull_of_sums(const std::vector<Vec2>& shape, const std::vector<Vec2>& points, double m);
/// Clips a convex polygon by a convex clipper (Sutherland–Hodgman).
ConvexRing clip(const ConvexRing& subject, const ConvexRing& clipper);
/// Signed area (shoelace).
double ring_area(const ConvexRing& r);
/// The bounding box of a ring (Box::empty() for none).
Box box_of(const ConvexRing& r);

}  // namespace revisit::motion::detail
