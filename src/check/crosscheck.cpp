// The polygon-vs-paving cross-check and paving files (see crosscheck.h).
#include "revisit/check/crosscheck.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>

#include "revisit/core/error.h"
#include "revisit/geometry/polygon_ops.h"

namespace revisit::check {

namespace {

using interval::Box;

bool has_area(const Box& b) { return b.xmin < b.xmax && b.ymin < b.ymax; }

// The box as an exact polygon set: its corners are doubles, hence exact rationals.
PolygonSet box_set(const Box& b) {
  return PolygonSet(geometry::box_polygon(FT(b.xmin), FT(b.ymin), FT(b.xmax), FT(b.ymax)));
}

// The union of the boxes with an area (degenerate boxes have no interior: the regularised
// rules cannot be broken by them).
PolygonSet union_of(const std::vector<Box>& boxes) {
  std::vector<PolygonSet> sets;
  sets.reserve(boxes.size());
  for (const Box& b : boxes)
    if (has_area(b)) sets.push_back(box_set(b));
  return geometry::join_all(sets);
}

// Bounding boxes of the components of a set, rounded outward (only used to skip boxes that
// cannot touch a component; the decision itself is exact).
std::vector<Box> component_bounds(const PolygonSet& set) {
  std::vector<PolygonWithHoles> parts;
  set.polygons_with_holes(std::back_inserter(parts));
  std::vector<Box> out;
  for (const PolygonWithHoles& p : parts) {
    const auto b = geometry::bounding_box(PolygonSet(p));
    if (b) out.push_back(*b);
  }
  return out;
}

bool may_touch(const Box& b, const std::vector<Box>& parts) {
  for (const Box& p : parts)
    if (overlap(b, p)) return true;
  return false;
}

// The boxes whose interior meets `bad` (a regularised set: positive area where non-empty),
// with the area of that part.
void collect(const std::vector<Box>& boxes, const PolygonSet& bad, Violation v,
             std::vector<Contradiction>& out) {
  if (bad.is_empty()) return;
  const std::vector<Box> parts = component_bounds(bad);
  for (const Box& b : boxes) {
    if (!has_area(b) || !may_touch(b, parts)) continue;
    const PolygonSet part = geometry::intersection(box_set(b), bad);
    if (!part.is_empty()) out.push_back({b, v, geometry::area_approx(part)});
  }
}

double sum_area(const std::vector<Box>& boxes) {
  double a = 0;
  for (const Box& b : boxes) a += b.area();
  return a;
}

}  // namespace

CrossCheck cross_check(const InOut<PolygonSet>& pair, const interval::Paving& paving) {
  CrossCheck r;
  r.inner_area_m2 = geometry::area_approx(pair.inner);
  r.outer_area_m2 = geometry::area_approx(pair.outer);
  r.inside_area_m2 = sum_area(paving.inside);
  r.inside_or_unknown_area_m2 = r.inside_area_m2 + sum_area(paving.unknown);
  r.inner_in_outer = geometry::is_subset(pair.inner, pair.outer);
  // Inside ⊆ X ⊆ X_out: whatever of the Inside boxes lies outside X_out is a contradiction.
  // One exact difference on the union decides it; only if it is not empty are the boxes
  // examined one by one.
  collect(paving.inside, geometry::difference(union_of(paving.inside), pair.outer),
          Violation::InsideNotInOuter, r.contradictions);
  // Outside ∩ X = ∅ and X_in ⊆ X: the Outside boxes must not meet the interior of X_in
  // (regularised intersection: touching along an edge or at a corner is not a meeting).
  collect(paving.outside, geometry::intersection(union_of(paving.outside), pair.inner),
          Violation::OutsideMeetsInner, r.contradictions);
  return r;
}

std::string describe(Violation v) {
  return v == Violation::InsideNotInOuter ? "inside box not in X_out" : "outside box meets X_in";
}

}  // namespace revisit::check
