// Box tests of WBACK, BACK and the first-hit set from their ray definitions (see ray_tests.h).
#include "revisit/interval/ray_tests.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <utility>

#include "revisit/core/error.h"

namespace revisit::interval {

namespace {

bool is_empty_box(const Box& b) { return !(b.xmin <= b.xmax) || !(b.ymin <= b.ymax); }

// Closed boxes that share no point (exact double comparisons).
bool disjoint(const Box& a, const Box& b) {
  return is_empty_box(b) || a.xmax < b.xmin || a.xmin > b.xmax || a.ymax < b.ymin || a.ymin > b.ymax;
}

Certainty classify(const BoxSet& set, const Box& q) {
  if (disjoint(q, set.bounds)) return Certainty::Outside;  // bounds ⊇ set: nothing of it in q
  return set.test(q);
}

Box to_box(const IVec2& v) { return {v.x.lower(), v.x.upper(), v.y.lower(), v.y.upper()}; }

// Enclosure of { x + t·u : x ∈ X, t ∈ [t1, t2], u ∈ U } (outward-rounded interval products:
// every true image point lies in the box whatever the signs of t and u).
Box image(const Box& x, const IVec2& u, double t1, double t2) {
  const Interval t(t1, t2);
  return to_box(to_ivec(x) + IVec2{t * u.x, t * u.y});
}

// One sub-direction's verdict: Hit (every ray of the sub-direction from every point of the
// box does what the set asks), Miss (every such ray fails), Unknown.
enum class Ray { Hit, Miss, Unknown };

enum class Mode { Weak, Strong, FirstHit };

struct Problem {
  BoxSet goal;
  BoxSet forbidden;  // empty_set() for WBACK / BACK
  double phi_a_deg;
  double phi_b_deg;
  double length_m;
  RayOptions options;
  Mode mode;
};

// The ordered sweep of one sub-direction (enclosure U of its unit vectors) over t ∈ [0, L].
// Time intervals are visited in increasing order (depth-first, lower half first), so two
// flags describe everything before the current interval:
//   clear — every earlier image box was proven Outside O (nothing forbidden met yet);
//   no_a  — every earlier image box was proven Outside A (the goal not met yet).
// Hit needs `clear` up to an image Inside A; Miss needs `no_a` over all of [0, L], or up to
// an image Inside O. When both flags are false neither can ever be proven: stop.
Ray sweep(const Problem& p, const Box& x, const IVec2& u, double h_min) {
  bool clear = true;
  bool no_a = true;
  std::vector<std::pair<double, double>> stack{{0.0, p.length_m}};
  while (!stack.empty()) {
    const auto [t1, t2] = stack.back();
    stack.pop_back();
    const Box y = image(x, u, t1, t2);
    const Certainty a = classify(p.goal, y);
    const Certainty o = classify(p.forbidden, y);
    // Hit at t0 = t1: X + t1·u ⊆ y ⊆ A, and [0, t1] is clear (earlier intervals and y).
    if (a == Certainty::Inside && o == Certainty::Outside && clear) return Ray::Hit;
    // O met first at t1: X + t1·u ⊆ y ⊆ O, and no point of A on [0, t1] (earlier and y).
    if (o == Certainty::Inside && a == Certainty::Outside && no_a) return Ray::Miss;
    if (a == Certainty::Outside && o == Certainty::Outside) continue;  // both flags survive
    const double mid = t1 + (t2 - t1) / 2;
    if (t2 - t1 > h_min && t1 < mid && mid < t2) {
      stack.push_back({mid, t2});
      stack.push_back({t1, mid});
      continue;
    }
    // An undecided leaf. The image at the single time `mid` is smaller than y: a last
    // chance for a hit (its [t1, mid] part is clear when o is Outside on all of y).
    if (clear && o == Certainty::Outside && a != Certainty::Outside) {
      const Box ym = image(x, u, mid, mid);
      if (classify(p.goal, ym) == Certainty::Inside) return Ray::Hit;
    }
    if (o != Certainty::Outside) clear = false;
    if (a != Certainty::Outside) no_a = false;
    if (!clear && !no_a) return Ray::Unknown;
  }
  // The whole reach is swept: a ray that never met A misses it (first-hit or not).
  return no_a ? Ray::Miss : Ray::Unknown;
}

// The farthest time at which a ray from the box could meet the goal or the forbidden set
// (a heuristic for when to stop bisecting directions, never used in a proof).
double relevant_time(const Problem& p, const Box& x) {
  double far = 0;
  for (const Box* b : {&p.goal.bounds, &p.forbidden.bounds}) {
    if (is_empty_box(*b)) continue;
    const double dx = std::max(std::fabs(x.xmin - b->xmax), std::fabs(x.xmax - b->xmin));
    const double dy = std::max(std::fabs(x.ymin - b->ymax), std::fabs(x.ymax - b->ymin));
    far = std::max(far, std::hypot(dx, dy));
  }
  return std::min(far, p.length_m);
}

struct Resolution {
  double h_min;     // shortest time interval, metres
  double t_scale;   // farthest relevant time, metres
  double box_side;  // the position box's largest side, metres
};

Ray direction_verdict(const Problem& p, const Box& x, const Resolution& r, double phi1, double phi2,
                      int depth) {
  const Ray v = sweep(p, x, unit_vector_range_deg(phi1, phi2), r.h_min);
  if (v != Ray::Unknown) return v;
  const double spread = (phi2 - phi1) * (M_PI / 180) * r.t_scale;
  const double mid = phi1 + (phi2 - phi1) / 2;
  if (depth >= p.options.max_direction_depth || spread <= r.box_side || !(phi1 < mid && mid < phi2)) {
    return Ray::Unknown;
  }
  const Ray left = direction_verdict(p, x, r, phi1, mid, depth + 1);
  if (p.mode == Mode::Weak) {
    // ∃φ: one sub-direction that hits is enough; all must miss for a miss.
    if (left == Ray::Hit) return Ray::Hit;
    const Ray right = direction_verdict(p, x, r, mid, phi2, depth + 1);
    if (right == Ray::Hit) return Ray::Hit;
    return left == Ray::Miss && right == Ray::Miss ? Ray::Miss : Ray::Unknown;
  }
  // ∀φ: one sub-direction that misses is enough; all must hit for a hit.
  if (left == Ray::Miss) return Ray::Miss;
  const Ray right = direction_verdict(p, x, r, mid, phi2, depth + 1);
  if (right == Ray::Miss) return Ray::Miss;
  return left == Ray::Hit && right == Ray::Hit ? Ray::Hit : Ray::Unknown;
}

Certainty decide(const Problem& p, const Box& x) {
  Resolution r;
  r.box_side = x.max_side();
  r.h_min = std::max(r.box_side / 2, std::ldexp(p.length_m, -40));
  r.t_scale = relevant_time(p, x);
  // The whole cell at once first (cheap, and decides most boxes far from a boundary).
  const Ray whole = sweep(p, x, unit_vector_range_deg(p.phi_a_deg, p.phi_b_deg), r.h_min);
  const bool weak = p.mode == Mode::Weak;
  if (whole == Ray::Hit) return Certainty::Inside;
  if (whole == Ray::Miss) return Certainty::Outside;
  // The two exact extreme directions: for ∀ a miss there disproves the box, for ∃ a hit
  // there proves it (their enclosures are the tightest, no angular spread).
  for (double phi : {p.phi_a_deg, p.phi_b_deg}) {
    const Ray v = sweep(p, x, unit_vector_range_deg(phi, phi), r.h_min);
    if (!weak && v == Ray::Miss) return Certainty::Outside;
    if (weak && v == Ray::Hit) return Certainty::Inside;
  }
  const Ray v = direction_verdict(p, x, r, p.phi_a_deg, p.phi_b_deg, 0);
  if (v == Ray::Hit) return Certainty::Inside;
  if (v == Ray::Miss) return Certainty::Outside;
  return Certainty::Unknown;
}

void check_problem(const HeadingCell& cell, double length_m) {
  if (!std::isfinite(cell.theta_a_deg) || !std::isfinite(cell.theta_b_deg) ||
      !(cell.theta_a_deg <= cell.theta_b_deg) || !(cell.theta_b_deg - cell.theta_a_deg < 180)) {
    throw Error(
        "interval: direction cell: need finite phi_a ≤ phi_b with phi_b − phi_a < 180 "
        "degrees (got " +
        std::to_string(cell.theta_a_deg) + ", " + std::to_string(cell.theta_b_deg) + ")");
  }
  if (!std::isfinite(length_m) || !(length_m > 0)) {
    throw Error("interval: ray length: need a positive number of metres (got " + std::to_string(length_m) +
                ")");
  }
}

BoxTest make_test(Problem p) {
  check_problem({p.phi_a_deg, p.phi_b_deg}, p.length_m);
  if (!p.goal.test) throw Error("interval: backprojection: no goal box test given");
  if (!p.forbidden.test) throw Error("interval: first-hit set: no forbidden box test given");
  auto shared = std::make_shared<const Problem>(std::move(p));
  return [shared](const Box& x) { return decide(*shared, x); };
}

}  // namespace

BoxSet empty_set() {
  return {[](const Box&) { return Certainty::Outside; }, Box{1, 0, 1, 0}};
}

BoxSet union_of(const std::vector<BoxSet>& members) {
  std::vector<BoxSet> kept;
  Box hull{1, 0, 1, 0};
  for (const BoxSet& m : members) {
    if (is_empty_box(m.bounds)) continue;
    if (!m.test) throw Error("interval: union_of: a member has no box test");
    kept.push_back(m);
    if (is_empty_box(hull)) {
      hull = m.bounds;
    } else {
      hull.xmin = std::min(hull.xmin, m.bounds.xmin);
      hull.xmax = std::max(hull.xmax, m.bounds.xmax);
      hull.ymin = std::min(hull.ymin, m.bounds.ymin);
      hull.ymax = std::max(hull.ymax, m.bounds.ymax);
    }
  }
  if (kept.empty()) return empty_set();
  auto shared = std::make_shared<const std::vector<BoxSet>>(std::move(kept));
  return {[shared](const Box& q) {
            Certainty c = Certainty::Outside;
            for (const BoxSet& m : *shared) {
              c = either(c, classify(m, q));
              if (c == Certainty::Inside) break;
            }
            return c;
          },
          hull};
}

BoxSet polygon_set(const std::vector<Vec2>& polygon) {
  if (polygon.size() < 3) {
    throw Error("interval: polygon: need at least 3 vertices (got " + std::to_string(polygon.size()) + ")");
  }
  Box b{polygon[0].x, polygon[0].x, polygon[0].y, polygon[0].y};
  for (const Vec2& v : polygon) {
    if (!std::isfinite(v.x) || !std::isfinite(v.y)) {
      throw Error("interval: polygon: coordinates must be finite");
    }
    b.xmin = std::min(b.xmin, v.x);
    b.xmax = std::max(b.xmax, v.x);
    b.ymin = std::min(b.ymin, v.y);
    b.ymax = std::max(b.ymax, v.y);
  }
  auto shared = std::make_shared<const std::vector<Vec2>>(polygon);
  return {[shared](const Box& q) { return polygon_contains(*shared, q); }, b};
}

Box slice_bounds(const Sensor& sensor, const Landmark& landmark) {
  if (landmark.shape.empty()) {
    throw Error("interval: landmark '" + landmark.id + "': no point or polygon");
  }
  double xmin = landmark.shape[0].x, xmax = xmin;
  double ymin = landmark.shape[0].y, ymax = ymin;
  for (const Vec2& v : landmark.shape) {
    xmin = std::min(xmin, v.x);
    xmax = std::max(xmax, v.x);
    ymin = std::min(ymin, v.y);
    ymax = std::max(ymax, v.y);
  }
  // Every pose that may see a point z of the landmark is within Rmax of z, and z within
  // position_error_m of the charted shape; the sum and the shifts are rounded outward.
  const Interval reach = Interval(sensor.range_max_m) + Interval(landmark.position_error_m);
  const Interval x = Interval(xmin, xmax) + Interval(-reach.upper(), reach.upper());
  const Interval y = Interval(ymin, ymax) + Interval(-reach.upper(), reach.upper());
  return {x.lower(), x.upper(), y.lower(), y.upper()};
}

IVec2 unit_vector_range_deg(double phi1_deg, double phi2_deg) {
  if (!(phi1_deg <= phi2_deg)) throw Error("interval::unit_vector_range_deg: need phi1 ≤ phi2");
  const IVec2 a = unit_vector_deg(phi1_deg);
  if (phi1_deg == phi2_deg) return a;
  const IVec2 b = unit_vector_deg(phi2_deg);
  Interval cx = boost::numeric::hull(a.x, b.x);
  Interval cy = boost::numeric::hull(a.y, b.y);
  // Multiples of 90° strictly inside: k from ⌊φ1/90⌋ to ⌈φ2/90⌉ over-covers them (the
  // quotients are rounded, so test each k·90 exactly; k·90 is an exact double here).
  const double k_lo = std::floor(phi1_deg / 90) - 1;
  const double k_hi = std::ceil(phi2_deg / 90) + 1;
  if (k_hi - k_lo > 8) return {Interval(-1.0, 1.0), Interval(-1.0, 1.0)};
  for (double k = k_lo; k <= k_hi; ++k) {
    const double phi = k * 90;
    if (!(phi1_deg < phi && phi < phi2_deg)) continue;
    const long r = ((static_cast<long>(k) % 4) + 4) % 4;  // u = (1,0), (0,1), (−1,0), (0,−1)
    const double ux = r == 0 ? 1 : r == 2 ? -1 : 0;
    const double uy = r == 1 ? 1 : r == 3 ? -1 : 0;
    cx = boost::numeric::hull(cx, Interval(ux));
    cy = boost::numeric::hull(cy, Interval(uy));
  }
  return {cx, cy};
}

BoxTest weak_backprojection(const BoxSet& goal, const HeadingCell& cell, double length_m,
                            const RayOptions& options) {
  return make_test({goal, empty_set(), cell.theta_a_deg, cell.theta_b_deg, length_m, options, Mode::Weak});
}

BoxTest strong_backprojection(const BoxSet& goal, const HeadingCell& cell, double length_m,
                              const RayOptions& options) {
  return make_test({goal, empty_set(), cell.theta_a_deg, cell.theta_b_deg, length_m, options, Mode::Strong});
}

BoxTest first_hit_set(const BoxSet& goal, const BoxSet& forbidden, const HeadingCell& cell, double length_m,
                      const RayOptions& options) {
  return make_test({goal, forbidden, cell.theta_a_deg, cell.theta_b_deg, length_m, options, Mode::FirstHit});
}

BoxTest all_of(std::vector<BoxTest> tests) {
  if (tests.empty()) throw Error("interval: all_of: no tests given");
  auto shared = std::make_shared<const std::vector<BoxTest>>(std::move(tests));
  return [shared](const Box& q) {
    Certainty c = Certainty::Inside;
    for (const BoxTest& t : *shared) {
      c = both(c, t(q));
      if (c == Certainty::Outside) break;
    }
    return c;
  };
}

BoxTest any_of(std::vector<BoxTest> tests) {
  if (tests.empty()) throw Error("interval: any_of: no tests given");
  auto shared = std::make_shared<const std::vector<BoxTest>>(std::move(tests));
  return [shared](const Box& q) {
    Certainty c = Certainty::Outside;
    for (const BoxTest& t : *shared) {
      c = either(c, t(q));
      if (c == Certainty::Inside) break;
    }
    return c;
  };
}

}  // namespace revisit::interval
