// Box tests of the paper's sets, from their definitions (see box_tests.h).
#include "revisit/interval/box_tests.h"
#include "revisit/interval/paver.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <utility>

#include "revisit/core/error.h"
#include "revisit/core/plain_geometry.h"

namespace revisit::interval {

namespace {

// The sensor's set in the vehicle-relative frame: S = { z : |z| ∈ [Rmin, Rmax] and
// bearing(z) ∈ bearings }. A position p "sees" z when z − p ∈ S.
struct SectorTest {
  double rmin_m;
  double rmax_m;
  BearingRange bearings;

  Certainty contains(const IVec2& z) const {
    const Certainty r = in_range(z, rmin_m, rmax_m);
    if (r == Certainty::Outside) return r;  // skip the cross products: already decided
    return both(r, bearings.contains(z));
  }
};

void check_sensor(const Sensor& s) {
  if (!std::isfinite(s.range_min_m) || !std::isfinite(s.range_max_m) || !(s.range_min_m >= 0) ||
      !(s.range_min_m < s.range_max_m)) {
    throw Error(
        "interval: sensor.range_min_m / range_max_m: need 0 ≤ range_min_m < "
        "range_max_m (got " +
        std::to_string(s.range_min_m) + ", " + std::to_string(s.range_max_m) + ")");
  }
  if (!(s.half_aperture_deg >= 0) || !(s.half_aperture_deg <= 180)) {
    throw Error(
        "interval: sensor.half_aperture_deg: need 0 ≤ half_aperture_deg ≤ 180, the "
        "HALF width (got " +
        std::to_string(s.half_aperture_deg) + ")");
  }
}

void check_cell(const HeadingCell& c) {
  if (!std::isfinite(c.theta_a_deg) || !std::isfinite(c.theta_b_deg) || !(c.theta_a_deg <= c.theta_b_deg)) {
    throw Error("interval: heading cell: need finite theta_a_deg ≤ theta_b_deg (got " +
                std::to_string(c.theta_a_deg) + ", " + std::to_string(c.theta_b_deg) + ")");
  }
}

void check_point(const Vec2& b, const char* what) {
  if (!std::isfinite(b.x) || !std::isfinite(b.y)) {
    throw Error(std::string("interval: ") + what + ": coordinates must be finite");
  }
}

void check_polygon(const std::vector<Vec2>& poly) {
  if (poly.size() < 3) {
    throw Error("interval: polygon landmark: need at least 3 vertices (got " + std::to_string(poly.size()) +
                ")");
  }
  for (const Vec2& v : poly) check_point(v, "polygon landmark vertex");
  // Validation only: rounding is irrelevant to a "≠ 0" check.
  if (!(signed_ring_area(poly) != 0)) {
    throw Error("interval: polygon landmark: zero area (degenerate polygon)");
  }
}

// The bearings seen over a heading cell. For θ3 = 180° every heading sees every direction
// (the arcs [θ − 180°, θ + 180°] are the full circle), whatever the cell: the general ∀
// formula would wrongly leave out an arc of width w, so that case is decided first. For
// θ3 < 180°, ∀: the complement of the union of the open excluded arcs (θ + θ3, θ + 360° − θ3)
// is [θb − θ3, θa + θ3] (empty when w > 2θ3); ∃: the union of the arcs is [θa − θ3, θb + θ3].
BearingRange cell_bearings(const Sensor& s, const HeadingCell& c, Quantifier q) {
  if (s.half_aperture_deg >= 180) return BearingRange::between(0, 360);
  const double t3 = s.half_aperture_deg;
  if (q == Quantifier::ForAll) return BearingRange(c.theta_b_deg, -t3, c.theta_a_deg, t3);
  return BearingRange(c.theta_a_deg, -t3, c.theta_b_deg, t3);
}

SectorTest cell_sector(const Sensor& s, const HeadingCell& c, Quantifier q) {
  return {s.range_min_m, s.range_max_m, cell_bearings(s, c, q)};
}

SectorTest ring_sector(const Sensor& s) {
  return {s.range_min_m, s.range_max_m, BearingRange::between(0, 360)};
}

// A landmark region for the ∃z / ∀z projections: a classifier of boxes w.r.t. the region,
// points certainly in it, and a bounding box containing it.
struct Region {
  std::function<Certainty(const Box&)> classify;
  std::vector<Vec2> points;
  Box bbox;
};

Box bounding_box(const std::vector<Vec2>& pts) {
  Box b{pts[0].x, pts[0].x, pts[0].y, pts[0].y};
  for (const Vec2& v : pts) {
    b.xmin = std::min(b.xmin, v.x);
    b.xmax = std::max(b.xmax, v.x);
    b.ymin = std::min(b.ymin, v.y);
    b.ymax = std::max(b.ymax, v.y);
  }
  return b;
}

// Resolution of the landmark bisection, tied to the position box so the Unknown layer of a
// paving keeps shrinking as eps does (q − P is as wide as q plus P), with a floor so a
// degenerate position box cannot make it endless.
double landmark_eps(const Box& positions, const Region& region) {
  return std::max(positions.max_side(), region.bbox.max_side() * 1e-6);
}

// { p : ∃ z ∈ R, z − p ∈ S } on the box P of positions.
// Inside (proven): a point z0 certainly in R, or a sub-box q proven ⊆ R, with q − P ⊆ S:
//   then for every p ∈ P that one z0 (any point of q) is seen.
// Outside (proven): every sub-box q not proven disjoint from R has q − P disjoint from S, and
//   those q cover R: no z ∈ R is seen from any p ∈ P.
Certainty exists_in_region(const Region& region, const Box& positions, const SectorTest& s) {
  const IVec2 p = to_ivec(positions);
  for (const Vec2& z0 : region.points) {
    if (s.contains(to_ivec(z0.x, z0.y) - p) == Certainty::Inside) return Certainty::Inside;
  }
  const double q_eps = landmark_eps(positions, region);
  bool undecided = false;
  std::vector<Box> stack{region.bbox};
  while (!stack.empty()) {
    const Box q = stack.back();
    stack.pop_back();
    const Certainty seen = s.contains(to_ivec(q) - p);
    if (seen == Certainty::Outside) continue;  // nothing of q is seen: q cannot help
    const Certainty in_b = region.classify(q);
    if (in_b == Certainty::Outside) continue;  // q has no point of R
    if (in_b == Certainty::Inside && seen == Certainty::Inside) return Certainty::Inside;
    Box a, b;
    if (q.max_side() <= q_eps || !bisect(q, a, b)) {
      undecided = true;  // keep looking: a later q may still prove Inside
      continue;
    }
    stack.push_back(b);
    stack.push_back(a);
  }
  return undecided ? Certainty::Unknown : Certainty::Outside;
}

// { p : ∀ z ∈ R, z − p ∈ S } on the box P of positions.
// Inside (proven): every sub-box q not proven disjoint from R has q − P ⊆ S (they cover R).
// Outside (proven): a point z0 certainly in R, or a sub-box q proven ⊆ R, with q − P
//   disjoint from S: every p ∈ P misses that z0.
Certainty forall_in_region(const Region& region, const Box& positions, const SectorTest& s) {
  const IVec2 p = to_ivec(positions);
  for (const Vec2& z0 : region.points) {
    if (s.contains(to_ivec(z0.x, z0.y) - p) == Certainty::Outside) return Certainty::Outside;
  }
  const double q_eps = landmark_eps(positions, region);
  bool undecided = false;
  std::vector<Box> stack{region.bbox};
  while (!stack.empty()) {
    const Box q = stack.back();
    stack.pop_back();
    const Certainty seen = s.contains(to_ivec(q) - p);
    if (seen == Certainty::Inside) continue;  // all of q is seen from all of P
    const Certainty in_r = region.classify(q);
    if (in_r == Certainty::Outside) continue;
    if (in_r == Certainty::Inside && seen == Certainty::Outside) return Certainty::Outside;
    Box a, b;
    if (q.max_side() <= q_eps || !bisect(q, a, b)) {
      undecided = true;
      continue;
    }
    stack.push_back(b);
    stack.push_back(a);
  }
  return undecided ? Certainty::Unknown : Certainty::Inside;
}

// Could the closed segment [a, b] meet the closed box q? false only when proven disjoint:
// separated along x or y (exact double comparisons) or all four corners strictly on one side
// of the segment's line (signs of outward-rounded orientations). For a segment and a box
// these three axes are the only candidate separating axes, so the test is exact up to
// rounding, and rounding only ever answers "may meet".
bool segment_may_meet_box(const Vec2& a, const Vec2& b, const Box& q) {
  if (std::max(a.x, b.x) < q.xmin || std::min(a.x, b.x) > q.xmax) return false;
  if (std::max(a.y, b.y) < q.ymin || std::min(a.y, b.y) > q.ymax) return false;
  const IVec2 ia = to_ivec(a.x, a.y);
  const IVec2 d = to_ivec(b.x, b.y) - ia;
  bool all_pos = true, all_neg = true;
  const double xs[2] = {q.xmin, q.xmax};
  const double ys[2] = {q.ymin, q.ymax};
  for (double x : xs) {
    for (double y : ys) {
      const Interval o = cross(d, to_ivec(x, y) - ia);
      all_pos = all_pos && o.lower() > 0;
      all_neg = all_neg && o.upper() < 0;
    }
  }
  return !(all_pos || all_neg);
}

// Winding number of the exact point c around the polygon, or Unknown if an orientation sign
// cannot be proven (c on or extremely near an edge that straddles its ordinate).
Certainty winding_contains(const std::vector<Vec2>& poly, double cx, double cy) {
  const IVec2 c = to_ivec(cx, cy);
  int winding = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[(i + 1) % poly.size()];
    const bool up = a.y <= cy && b.y > cy;
    const bool down = a.y > cy && b.y <= cy;
    if (!up && !down) continue;
    const IVec2 ia = to_ivec(a.x, a.y);
    const Interval o = cross(to_ivec(b.x, b.y) - ia, c - ia);
    if (o.lower() <= 0 && o.upper() >= 0) return Certainty::Unknown;
    if (up && o.lower() > 0) ++winding;    // c strictly left of an upward edge
    if (down && o.upper() < 0) --winding;  // c strictly right of a downward edge
  }
  return winding != 0 ? Certainty::Inside : Certainty::Outside;
}

Region polygon_region(const std::vector<Vec2>& poly) {
  auto shared = std::make_shared<const std::vector<Vec2>>(poly);
  return {[shared](const Box& q) { return polygon_contains(*shared, q); }, poly, bounding_box(poly)};
}

Region disk_region(const Vec2& centre, double radius_m) {
  const IVec2 c = to_ivec(centre.x, centre.y);
  const Interval r2 = boost::numeric::square(Interval(radius_m));
  // norm2 over q − c encloses the squared distances from c to the points of q; its lower
  // bound is the nearest point, its upper bound the farthest corner. Inside compares with
  // the smaller r², Outside with the larger one.
  auto classify = [c, r2](const Box& q) {
    const Interval d2 = norm2(to_ivec(q) - c);
    if (d2.lower() > r2.upper()) return Certainty::Outside;
    if (d2.upper() <= r2.lower()) return Certainty::Inside;
    return Certainty::Unknown;
  };
  // The bounding box is rounded outward (interval endpoints), so it surely contains the
  // disk: the bisection's Outside claim relies on the box covering the region.
  const Interval xs = Interval(centre.x) + Interval(-radius_m, radius_m);
  const Interval ys = Interval(centre.y) + Interval(-radius_m, radius_m);
  return {classify, {centre}, Box{xs.lower(), xs.upper(), ys.lower(), ys.upper()}};
}

void check_error(double error_m) {
  if (!std::isfinite(error_m) || !(error_m >= 0)) {
    throw Error("interval: landmark position_error_m: need a finite value ≥ 0 (got " +
                std::to_string(error_m) + ")");
  }
}

}  // namespace

Certainty polygon_contains(const std::vector<Vec2>& polygon, const Box& q) {
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    if (segment_may_meet_box(polygon[i], polygon[(i + 1) % polygon.size()], q)) {
      return Certainty::Unknown;
    }
  }
  // q is connected and misses the boundary, so it is all interior or all exterior: one of
  // its (exact) corners decides.
  return winding_contains(polygon, q.xmin, q.ymin);
}

BoxTest visibility(const Sensor& sensor, const Pose& pose) {
  check_sensor(sensor);
  check_point({pose.x_m, pose.y_m}, "pose");
  const double t3 = sensor.half_aperture_deg;
  const SectorTest s{
      sensor.range_min_m, sensor.range_max_m,
      t3 >= 180 ? BearingRange::between(0, 360) : BearingRange(pose.theta_deg, -t3, pose.theta_deg, t3)};
  const IVec2 x = to_ivec(pose.x_m, pose.y_m);
  return [s, x](const Box& z) { return s.contains(to_ivec(z) - x); };
}

BoxTest point_slice(const Sensor& sensor, const Vec2& landmark, const HeadingCell& cell,
                    Quantifier quantifier) {
  check_sensor(sensor);
  check_cell(cell);
  check_point(landmark, "point landmark");
  const SectorTest s = cell_sector(sensor, cell, quantifier);
  const IVec2 b = to_ivec(landmark.x, landmark.y);
  // The set is exactly { p : b − p ∈ S }, so the sector test on the box b − P decides it.
  return [s, b](const Box& p) { return s.contains(b - to_ivec(p)); };
}

BoxTest polygon_slice(const Sensor& sensor, const std::vector<Vec2>& polygon, const HeadingCell& cell,
                      Quantifier quantifier) {
  check_sensor(sensor);
  check_cell(cell);
  check_polygon(polygon);
  const SectorTest s = cell_sector(sensor, cell, quantifier);
  const Region r = polygon_region(polygon);
  // Both quantifiers are "∃ z ∈ B" sets; only the sector differs (∀ or ∃ heading bearings).
  return [s, r](const Box& p) { return exists_in_region(r, p, s); };
}

BoxTest uncertain_point_slice(const Sensor& sensor, const Vec2& landmark, double error_m,
                              const HeadingCell& cell, Quantifier quantifier) {
  check_error(error_m);
  if (error_m == 0) return point_slice(sensor, landmark, cell, quantifier);
  check_sensor(sensor);
  check_cell(cell);
  check_point(landmark, "point landmark");
  const SectorTest s = cell_sector(sensor, cell, quantifier);
  const Region r = disk_region(landmark, error_m);
  if (quantifier == Quantifier::ForAll) {
    return [s, r](const Box& p) { return forall_in_region(r, p, s); };
  }
  return [s, r](const Box& p) { return exists_in_region(r, p, s); };
}

BoxTest slice(const Sensor& sensor, const Landmark& landmark, const HeadingCell& cell,
              Quantifier quantifier) {
  if (landmark.is_point()) {
    return uncertain_point_slice(sensor, landmark.shape[0], landmark.position_error_m, cell, quantifier);
  }
  if (landmark.position_error_m != 0) {
    throw Error("interval: landmark '" + landmark.id +
                "': a polygon with position_error_m is not supported by the paving "
                "reference; give position_error_m only for point landmarks");
  }
  return polygon_slice(sensor, landmark.shape, cell, quantifier);
}

BoxTest a2d(const Sensor& sensor, const Landmark& landmark) {
  check_sensor(sensor);
  const SectorTest ring = ring_sector(sensor);
  if (landmark.shape.empty()) {
    throw Error("interval: landmark '" + landmark.id + "': no point or polygon");
  }
  if (landmark.is_point()) {
    check_point(landmark.shape[0], "point landmark");
    check_error(landmark.position_error_m);
    if (landmark.position_error_m == 0) {
      const IVec2 b = to_ivec(landmark.shape[0].x, landmark.shape[0].y);
      return [ring, b](const Box& p) { return ring.contains(b - to_ivec(p)); };
    }
    const Region r = disk_region(landmark.shape[0], landmark.position_error_m);
    return [ring, r](const Box& p) { return exists_in_region(r, p, ring); };
  }
  if (landmark.position_error_m != 0) {
    throw Error("interval: landmark '" + landmark.id +
                "': a polygon with position_error_m is not supported by the paving "
                "reference; give position_error_m only for point landmarks");
  }
  check_polygon(landmark.shape);
  const Region r = polygon_region(landmark.shape);
  return [ring, r](const Box& p) { return exists_in_region(r, p, ring); };
}

}  // namespace revisit::interval
