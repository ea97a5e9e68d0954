// Exact predicates on the doubles of a map (revisit::io::map::detail, private to src/io/map): every
// double is a rational, so these answers are exact: a start a hair outside an obstacle is
// accepted, one touching it is not, and a thin polygon's orientation is never wrong.
#pragma once

#include <vector>

#include "revisit/core/map.h"

namespace revisit::io::map::detail {

/// True if at least 3 vertices are given and all lie on one line.
bool all_collinear(const std::vector<Vec2>& vertices);

/// True if the ring (open, at least 3 vertices) winds clockwise: its shoelace sum is negative.
bool is_clockwise(const std::vector<Vec2>& ring);

/// p inside the simple polygon or on its boundary.
bool inside_or_on(const Vec2& p, const std::vector<Vec2>& polygon);

/// The closed disk (radius ≥ 0) meets the closed polygon.
bool disk_meets(const Vec2& centre, double radius, const std::vector<Vec2>& polygon);

/// Two closed simple polygons meet (share at least one point).
bool polygons_meet(const std::vector<Vec2>& a, const std::vector<Vec2>& b);

}  // namespace revisit::io::map::detail
