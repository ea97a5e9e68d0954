// revisit::geometry clearance — where a leg after the first starts (DESIGN.md §11, paper
// Fig. 9): the centre of a largest disk inside a certified (inner) set. The centre is searched
// in doubles (a best-first subdivision of the set's box on the distance to its boundary, the
// doubles only steering the search); the radius written is certified exactly: the closed disk
// lies in the interior of the exact set.
#pragma once

#include <optional>

#include "revisit/core/kernel.h"
#include "revisit/core/map.h"

namespace revisit::geometry {

/// A disk in local metres.
struct Disk {
  Vec2 centre;
  double radius_m = 0;
};

/// The largest r (a double) such that the closed disk of radius r around c lies in the
/// interior of `set`, certified exactly: c lies in the interior, and r² is strictly below the
/// exact squared distance from c to every edge of the set's boundary. 0 if c is not interior.
double certified_clearance(const PolygonSet& set, const Vec2& c);

/// A largest disk inside `set` (an inner set: what lies inside it carries its guarantee): its
/// centre (rounded to a micrometre) within about 0.1 % of the set's size of the optimum, its
/// radius certified by certified_clearance. The same set gives the same disk, whatever was
/// computed before (the search reads the exact coordinates). Nothing for an empty set.
std::optional<Disk> largest_inscribed_disk(const InnerSet& set);

}  // namespace revisit::geometry
