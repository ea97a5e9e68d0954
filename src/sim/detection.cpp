#include "revisit/sim/detection.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "revisit/core/plain_geometry.h"
#include "revisit/core/units.h"

namespace revisit::sim {
namespace {

// Contact points are accepted on a piece within these slacks. A slack can only accept a
// contact that misses a piece by ~1e-12 m (or rad): far below anything the certified sets
// resolve (their tolerances are ≥ 1e-6 m), and never a reason to skip a true contact.
constexpr double kParamSlack = 1e-12;
constexpr double kAngleSlack = 1e-12;

Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
double norm(Vec2 a) { return std::hypot(a.x, a.y); }
Vec2 unit(double angle) { return {std::cos(angle), std::sin(angle)}; }

/// Angle reduced to (−π, π].
double wrap(double a) {
  a = std::remainder(a, 2 * kPi);
  return a <= -kPi ? a + 2 * kPi : a;
}

struct Segment {
  Vec2 p, q;
};

/// A circular arc: centre, radius, angles mid ± half (half ≥ π: the full circle).
struct Arc {
  Vec2 c;
  double r = 0;
  double mid = 0;
  double half = kPi;
};

bool on_arc(const Arc& arc, Vec2 z, double slack = kAngleSlack) {
  if (arc.half >= kPi) return true;
  const Vec2 d = z - arc.c;
  return std::abs(wrap(std::atan2(d.y, d.x) - arc.mid)) <= arc.half + slack;
}

/// Parameter of the projection of z on the segment's line (0 at p, 1 at q).
double segment_parameter(const Segment& s, Vec2 z) {
  const Vec2 d = s.q - s.p;
  const double dd = dot(d, d);
  return dd > 0 ? dot(z - s.p, d) / dd : 0;
}

/// A region's boundary as pieces (end points listed apart) and its membership test.
struct Pieces {
  std::vector<Vec2> points;
  std::vector<Segment> segments;
  std::vector<Arc> arcs;
};

/// The sector at its pose at t = 0.
Pieces sector_pieces(const Sonar& s, const Vec2& x, double theta) {
  Pieces p;
  const double rmin = s.range_min_m, rmax = s.range_max_m;
  if (s.half_aperture_rad >= kPi) {
    p.arcs.push_back({x, rmax, theta, kPi});
    if (rmin > 0) p.arcs.push_back({x, rmin, theta, kPi});
    return p;
  }
  for (double side : {-1.0, 1.0}) {
    const Vec2 u = unit(theta + side * s.half_aperture_rad);
    const Segment radial{x + rmin * u, x + rmax * u};
    p.segments.push_back(radial);
    p.points.push_back(radial.p);
    p.points.push_back(radial.q);
  }
  p.arcs.push_back({x, rmax, theta, s.half_aperture_rad});
  if (rmin > 0) p.arcs.push_back({x, rmin, theta, s.half_aperture_rad});
  return p;
}

/// A point or polygon dilated by e: its vertices, its edges pushed out by e and a full circle
/// at every vertex. This superset of the true boundary lies inside the dilated region (each
/// piece is at distance ≤ e from the shape), so a contact with any piece is a real contact.
Pieces region_pieces(const std::vector<Vec2>& shape, double e) {
  Pieces p;
  const std::size_t n = shape.size();
  if (e <= 0) {
    p.points = shape;
    if (n >= 2)
      for (std::size_t i = 0; i < n; ++i) p.segments.push_back({shape[i], shape[(i + 1) % n]});
    return p;
  }
  for (const Vec2& v : shape) p.arcs.push_back({v, e, 0, kPi});
  if (n >= 3)
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 a = shape[i], b = shape[(i + 1) % n], d = b - a;
      const double len = norm(d);
      if (len == 0) continue;
      // Both sides: which side is outward depends on the orientation, and the inner offset
      // also lies within distance e of the polygon.
      for (double side : {-1.0, 1.0}) {
        const Vec2 off = (side * e / len) * Vec2{d.y, -d.x};
        p.segments.push_back({a + off, b + off});
        p.points.push_back(a + off);
        p.points.push_back(b + off);
      }
    }
  return p;
}

bool in_region(const std::vector<Vec2>& shape, double e, const Vec2& z) {
  if (shape.size() >= 3 && in_ring(shape, z)) return true;
  if (shape.size() == 1) return norm(z - shape.front()) <= e;
  return distance_to_polygon(shape, z) <= e;
}

// ---- static intersection tests (for "already meeting at t = 0") ----------------------------

bool segments_meet(const Segment& a, const Segment& b) {
  const Vec2 da = a.q - a.p, db = b.q - b.p;
  const double d1 = cross(db, a.p - b.p), d2 = cross(db, a.q - b.p);
  const double d3 = cross(da, b.p - a.p), d4 = cross(da, b.q - a.p);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  auto on = [](const Segment& s, Vec2 z, double c) {
    if (c != 0) return false;
    return std::min(s.p.x, s.q.x) <= z.x && z.x <= std::max(s.p.x, s.q.x) && std::min(s.p.y, s.q.y) <= z.y &&
           z.y <= std::max(s.p.y, s.q.y);
  };
  return on(b, a.p, d1) || on(b, a.q, d2) || on(a, b.p, d3) || on(a, b.q, d4);
}

bool segment_meets_arc(const Segment& s, const Arc& arc) {
  const Vec2 d = s.q - s.p, w = s.p - arc.c;
  const double a = dot(d, d), b = 2 * dot(d, w), c = dot(w, w) - arc.r * arc.r;
  if (a == 0) return std::abs(norm(w) - arc.r) <= 0 && on_arc(arc, s.p);
  const double disc = b * b - 4 * a * c;
  if (disc < 0) return false;
  const double sq = std::sqrt(disc);
  for (double root : {(-b - sq) / (2 * a), (-b + sq) / (2 * a)})
    if (root >= -kParamSlack && root <= 1 + kParamSlack && on_arc(arc, s.p + root * d)) return true;
  return false;
}

bool arcs_meet(const Arc& a, const Arc& b) {
  const Vec2 w = b.c - a.c;
  const double dist = norm(w);
  if (dist == 0) {
    if (a.r != b.r) return false;
    // Same circle: they meet if either arc's middle lies on the other.
    return on_arc(b, a.c + a.r * unit(a.mid)) || on_arc(a, b.c + b.r * unit(b.mid)) || a.half >= kPi ||
           b.half >= kPi;
  }
  if (dist > a.r + b.r || dist < std::abs(a.r - b.r)) return false;
  const double along = (a.r * a.r - b.r * b.r + dist * dist) / (2 * dist);
  const double h = std::sqrt(std::max(0.0, a.r * a.r - along * along));
  const Vec2 e = (1 / dist) * w, n{-e.y, e.x};
  for (double side : {-1.0, 1.0}) {
    const Vec2 z = a.c + along * e + (side * h) * n;
    if (on_arc(a, z) && on_arc(b, z)) return true;
  }
  return false;
}

bool boundaries_meet(const Pieces& a, const Pieces& b) {
  for (const Segment& s : a.segments) {
    for (const Segment& t : b.segments)
      if (segments_meet(s, t)) return true;
    for (const Arc& c : b.arcs)
      if (segment_meets_arc(s, c)) return true;
  }
  for (const Arc& c : a.arcs) {
    for (const Segment& t : b.segments)
      if (segment_meets_arc(t, c)) return true;
    for (const Arc& d : b.arcs)
      if (arcs_meet(c, d)) return true;
  }
  return false;
}

// ---- contact events: a piece moving with velocity v against a static piece -----------------
// Each returns the smallest root t ≥ 0 whose contact point lies on both pieces (kNever if
// none). Roots within kParamSlack below 0 are taken as 0.

double clamp_root(double t) { return t >= -kParamSlack ? std::max(t, 0.0) : kNever; }

/// A point moving from p with velocity v hits the static segment.
double point_vs_segment(Vec2 p, Vec2 v, const Segment& s) {
  const Vec2 d = s.q - s.p, w = s.p - p;
  const double den = cross(v, d);
  const double scale = norm(v) * norm(d);
  if (std::abs(den) > 1e-15 * scale) {
    const double t = cross(w, d) / den, param = cross(w, v) / den;
    if (param < -kParamSlack || param > 1 + kParamSlack) return kNever;
    return clamp_root(t);
  }
  // Parallel: only a collinear point touches, first at the nearer end (or now, if on it).
  if (std::abs(cross(w, v)) > 1e-12 * norm(v) * std::max(1.0, norm(w))) return kNever;
  const double t0 = dot(w, v), t1 = dot(s.q - p, v);
  const double vv = dot(v, v);
  const double lo = std::min(t0, t1) / vv, hi = std::max(t0, t1) / vv;
  if (hi < -kParamSlack) return kNever;
  return std::max(lo, 0.0);
}

/// A point moving from p with velocity v hits the static arc.
double point_vs_arc(Vec2 p, Vec2 v, const Arc& arc) {
  const Vec2 w = p - arc.c;
  const double a = dot(v, v), b = 2 * dot(v, w), c = dot(w, w) - arc.r * arc.r;
  const double disc = b * b - 4 * a * c;
  if (disc < 0 || a == 0) return kNever;
  const double sq = std::sqrt(disc);
  double best = kNever;
  for (double root : {(-b - sq) / (2 * a), (-b + sq) / (2 * a)}) {
    const double t = clamp_root(root);
    if (t < best && on_arc(arc, p + root * v)) best = t;
  }
  return best;
}

/// The arc moving with velocity v becomes tangent to the static segment at an interior point.
double arc_vs_segment(const Arc& arc, Vec2 v, const Segment& s) {
  const Vec2 d = s.q - s.p;
  const double len = norm(d);
  if (len == 0) return kNever;
  const Vec2 n{-d.y / len, d.x / len};
  const double nv = dot(n, v);
  if (std::abs(nv) <= 1e-15 * norm(v)) return kNever;
  double best = kNever;
  for (double side : {-1.0, 1.0}) {
    // Signed distance of the moving centre to the line equals ±r: the circle is tangent.
    const double root = (side * arc.r - dot(n, arc.c - s.p)) / nv;
    const double t = clamp_root(root);
    if (!(t < best)) continue;
    const Vec2 centre = arc.c + root * v;
    const Vec2 z = centre - (side * arc.r) * n;
    const double param = segment_parameter(s, z);
    if (param >= -kParamSlack && param <= 1 + kParamSlack && on_arc({centre, arc.r, arc.mid, arc.half}, z))
      best = t;
  }
  return best;
}

/// The arc `a` moving with velocity v becomes tangent to the static arc `b`.
double arc_vs_arc(const Arc& a, Vec2 v, const Arc& b) {
  double best = kNever;
  const Vec2 w = a.c - b.c;
  const double qa = dot(v, v), qb = 2 * dot(v, w);
  if (qa == 0) return kNever;
  for (double rho : {a.r + b.r, std::abs(a.r - b.r)}) {
    if (rho <= 0) continue;
    const double qc = dot(w, w) - rho * rho;
    const double disc = qb * qb - 4 * qa * qc;
    if (disc < 0) continue;
    const double sq = std::sqrt(disc);
    for (double root : {(-qb - sq) / (2 * qa), (-qb + sq) / (2 * qa)}) {
      const double t = clamp_root(root);
      if (!(t < best)) continue;
      const Vec2 centre = a.c + root * v;
      const Vec2 to_b = b.c - centre;
      const double dist = norm(to_b);
      if (dist == 0) continue;
      const Vec2 e = (1 / dist) * to_b;
      // External or b inside a's circle: the contact is on a's circle towards b's centre;
      // a inside b's circle: on the far side of a from b's centre.
      const Vec2 z = (rho == a.r + b.r || a.r > b.r) ? centre + a.r * e : centre - a.r * e;
      if (on_arc({centre, a.r, a.mid, a.half}, z) && on_arc(b, z)) best = t;
    }
  }
  return best;
}

Vec2 neg(Vec2 a) { return {-a.x, -a.y}; }

}  // namespace

Sonar sonar_of(const Sensor& sensor) {
  return {sensor.range_min_m, sensor.range_max_m, radians(sensor.half_aperture_deg)};
}

Sonar ring_of(const Sonar& sonar) { return {sonar.range_min_m, sonar.range_max_m, kPi}; }

Vec2 Course::direction() const { return unit(theta_rad); }

Vec2 Course::at(double t_m) const { return origin + t_m * direction(); }

bool sees_point(const Sonar& s, const Vec2& x, double theta_rad, const Vec2& z) {
  const Vec2 d = z - x;
  const double r = norm(d);
  if (r < s.range_min_m || r > s.range_max_m) return false;
  if (s.half_aperture_rad >= kPi) return true;
  // atan2(0, 0) = 0: with Rmin = 0 the apex itself lies on the axis, as in eq. 3.
  return std::abs(wrap(std::atan2(d.y, d.x) - theta_rad)) <= s.half_aperture_rad;
}

bool sees_region(const Sonar& s, const Vec2& x, double theta_rad, const std::vector<Vec2>& shape, double e) {
  if (shape.size() == 1 && e <= 0) return sees_point(s, x, theta_rad, shape.front());
  const Pieces a = sector_pieces(s, x, theta_rad), b = region_pieces(shape, e);
  for (const Vec2& v : shape)
    if (sees_point(s, x, theta_rad, v)) return true;
  // A point of the sector (on its outer arc, which every aperture has) inside the region.
  if (in_region(shape, e, x + s.range_max_m * unit(theta_rad))) return true;
  return boundaries_meet(a, b);
}

std::vector<std::array<double, 2>> detection_intervals(const Sonar& s, const Course& course, const Vec2& b) {
  // Course frame: along-track a, cross-track c. At time t the landmark is at (a − t, c) from
  // the vehicle, and the sector's section at cross-track c is a set of along-track values s:
  // range Rmin² ≤ s² + c² ≤ Rmax², bearing |atan2(c, s)| ≤ θ3 ⟺ s ≥ |c|·cot θ3 (θ3 < π).
  if (course.drift_rad != 0) throw std::logic_error("detection_intervals: a course with drift");
  const Vec2 u = course.direction(), d = b - course.origin;
  const double a = dot(d, u), c = cross(u, d);
  std::vector<std::array<double, 2>> out;
  const double rmax2 = s.range_max_m * s.range_max_m - c * c;
  if (rmax2 < 0) return out;
  const double hi = std::sqrt(rmax2);
  const double lo = std::sqrt(std::max(0.0, s.range_min_m * s.range_min_m - c * c));
  std::vector<std::array<double, 2>> section;
  if (lo == 0) {
    section.push_back({-hi, hi});
  } else {
    section.push_back({-hi, -lo});
    section.push_back({lo, hi});
  }
  if (s.half_aperture_rad < kPi) {
    const double bound = std::abs(c) * std::cos(s.half_aperture_rad) / std::sin(s.half_aperture_rad);
    for (auto& iv : section) iv[0] = std::max(iv[0], bound);
  }
  // Along the course the landmark's along-track value a − t decreases: [lo, hi] is crossed
  // for t ∈ [a − hi, a − lo]; the later section (smaller s) comes second.
  for (auto it = section.rbegin(); it != section.rend(); ++it) {
    const auto& iv = *it;
    if (iv[0] > iv[1]) continue;
    const double t0 = a - iv[1], t1 = a - iv[0];
    if (t1 < 0) continue;
    out.push_back({std::max(t0, 0.0), t1});
  }
  std::sort(out.begin(), out.end());
  return out;
}

double first_detection(const Sonar& s, const Course& course, const Vec2& b) {
  // The closed form holds for a sector moving along its axis; across it, the contact events.
  if (course.drift_rad != 0) return first_detection(s, course, std::vector<Vec2>{b}, 0);
  const auto intervals = detection_intervals(s, course, b);
  return intervals.empty() ? kNever : intervals.front()[0];
}

double first_detection(const Sonar& s, const Course& course, const std::vector<Vec2>& shape, double e) {
  if (shape.empty()) return kNever;
  if (shape.size() == 1 && e <= 0 && course.drift_rad == 0) return first_detection(s, course, shape.front());
  if (sees_region(s, course.origin, course.sonar_rad(), shape, e)) return 0;
  const Vec2 u = course.direction();
  const Pieces a = sector_pieces(s, course.origin, course.sonar_rad()), b = region_pieces(shape, e);
  double best = kNever;
  // Sector end points (moving with u) against the region's pieces.
  for (const Vec2& p : a.points) {
    for (const Segment& t : b.segments) best = std::min(best, point_vs_segment(p, u, t));
    for (const Arc& c : b.arcs) best = std::min(best, point_vs_arc(p, u, c));
  }
  // The region's end points (moving with −u relative to the sector) against the sector's.
  for (const Vec2& q : b.points) {
    for (const Segment& t : a.segments) best = std::min(best, point_vs_segment(q, neg(u), t));
    for (const Arc& c : a.arcs) best = std::min(best, point_vs_arc(q, neg(u), c));
  }
  // Tangencies of interiors: sector arcs vs region edges and arcs, region arcs vs radial edges.
  for (const Arc& c : a.arcs) {
    for (const Segment& t : b.segments) best = std::min(best, arc_vs_segment(c, u, t));
    for (const Arc& d : b.arcs) best = std::min(best, arc_vs_arc(c, u, d));
  }
  for (const Arc& d : b.arcs)
    for (const Segment& t : a.segments) best = std::min(best, arc_vs_segment(d, neg(u), t));
  return best;
}

double distance_to_polygon(const std::vector<Vec2>& r, const Vec2& p) {
  if (r.size() == 1) return norm(p - r.front());
  if (in_ring(r, p)) return 0;
  double best = kNever;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const Segment s{r[i], r[(i + 1) % r.size()]};
    const double param = std::clamp(segment_parameter(s, p), 0.0, 1.0);
    best = std::min(best, norm(p - (s.p + param * (s.q - s.p))));
  }
  return best;
}

double first_entry(const Course& course, const std::vector<Vec2>& polygon) {
  if (in_ring(polygon, course.origin)) return 0;
  const Vec2 u = course.direction();
  double best = kNever;
  for (std::size_t i = 0; i < polygon.size(); ++i)
    best =
        std::min(best, point_vs_segment(course.origin, u, {polygon[i], polygon[(i + 1) % polygon.size()]}));
  return best;
}

std::vector<Vec2> sector_outline(const Sonar& s, const Vec2& x, double theta_rad, double step_deg) {
  std::vector<Vec2> out;
  const double half = std::min(s.half_aperture_rad, kPi);
  const int n = std::max(2, static_cast<int>(std::ceil(2 * half / radians(step_deg))));
  for (int i = 0; i <= n; ++i) out.push_back(x + s.range_max_m * unit(theta_rad - half + 2 * half * i / n));
  if (s.range_min_m > 0)
    for (int i = n; i >= 0; --i) out.push_back(x + s.range_min_m * unit(theta_rad - half + 2 * half * i / n));
  else
    out.push_back(x);
  return out;
}

}  // namespace revisit::sim
