// Certified annular sectors, rings and disks as exact polygons.
//
// A curved boundary is replaced by a polygonal chain on the safe side of it:
//  * Chord chain: every vertex inside the closed disk of radius r (checked exactly), so the
//    chain — and the polygon on its inner side — stays inside the disk (a disk is convex).
//  * Tangent chain: every segment at distance ≥ r from the centre (checked exactly), so
//    the whole disk lies on the inner side of the chain.
// Chains are angularly monotone (consecutive vertices turn counter-clockwise by less than
// half a turn, checked exactly), so a sector polygon is {ρ·u(β) : β ∈ [β1, β2],
// ρ_in(β) ≤ ρ ≤ ρ_out(β)} and containments follow from the radial bounds of its chains.
// Straight edges lie on certified rational rays: narrowed for inner, widened for outer.
#include "revisit/geometry/shapes.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "revisit/core/error.h"
#include "revisit/geometry/directions.h"
#include "revisit/geometry/polygon_ops.h"

namespace revisit::geometry {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kGridBits = 24;       // free vertices are integers / 2^24 m
constexpr double kMaxStepDeg = 30;  // never coarser than this, whatever the tolerance

enum class ArcSide { Chord, Tangent };

double on_grid(double v) { return std::ldexp(std::nearbyint(std::ldexp(v, kGridBits)), -kGridBits); }

/// Angular step (degrees) so that the chain is within tol of the circle of radius r.
/// Uses the tangent excess r·(1/cos(Δ/2) − 1), the larger of the two, for both sides.
double step_deg(double r, double tol) {
  if (r <= 0) return kMaxStepDeg;
  // cos(half) = r / (r + tol), written as 1 − cos(half) = 2 sin²(half / 2) = tol / (r + tol):
  // acos(r / (r + tol)) is 0 once tol / r is below 1e-16 (a zero step, then an infinite count).
  const double half = 2 * std::asin(std::sqrt(tol / (2 * (r + tol))));
  return std::min(kMaxStepDeg, 2 * half * 180 / kPi);
}

/// Most segments of one arc chain: beyond, the tolerance is meaningless for the radius.
constexpr double kMaxArcSegments = 1e6;

FT squared_norm(const Point& p) { return p.x() * p.x() + p.y() * p.y(); }

/// Exact: the segment pq stays at distance ≥ r from the origin (r2 = r²).
bool segment_outside(const Point& p, const Point& q, const FT& r2) {
  const FT dx = q.x() - p.x(), dy = q.y() - p.y();
  const FT dd = dx * dx + dy * dy;
  const FT t = -(p.x() * dx + p.y() * dy);  // parameter of the closest point, times dd
  if (t <= 0) return squared_norm(p) >= r2;
  if (t >= dd) return squared_norm(q) >= r2;
  return squared_norm(p) * dd - t * t >= r2 * dd;
}

/// Exact: q is strictly counter-clockwise of p (cross product > 0).
bool turns_left(const Point& p, const Point& q) { return p.x() * q.y() - p.y() * q.x() > 0; }

Point point_on_ray(const RationalDirection& d, double rho) {
  // The direction's coordinates are dyadics of ≤ 33 bits: exact doubles.
  return Point(FT(rho) * FT(d.x.get_d()), FT(rho) * FT(d.y.get_d()));
}

/// A chain approximating the arc of radius r from bearing a to b (degrees, a < b, b − a ≤
/// 360). `first` / `last`, when given, are the certified rays the end vertices must lie on;
/// without them (a closed circle) the last vertex is dropped. Verified exactly; retries
/// with a safer radius factor if a check fails.
std::vector<Point> arc_chain(double r, double a, double b, const RationalDirection* first,
                             const RationalDirection* last, ArcSide side, double tol) {
  const double segments = std::ceil((b - a) / step_deg(r, tol));
  if (!(segments <= kMaxArcSegments))  // also NaN and infinity: never cast those to int
    throw Error(Parameter{"tol_m"}, "an arc of radius " + std::to_string(r) + " m at tolerance " +
                                        std::to_string(tol) +
                                        " m would need more than 1e6 segments; give a larger tolerance (at "
                                        "least 1e-4 m)");
  const int n = std::max(1, static_cast<int>(segments));
  const double step = (b - a) / n;
  const bool closed = first == nullptr;
  const FT r2 = FT(r) * FT(r);
  for (int attempt = 0; attempt < 8; ++attempt) {
    // Chords: slightly inside the circle. Tangents: the circumscribed radius, slightly out.
    // The margin (relative 2^-20, growing per attempt, plus two grid steps) absorbs the
    // rounding of the vertices to the grid; the exact checks below are what certify.
    const double nudge = std::ldexp(1.0, -20 + 2 * attempt);
    const double grid_margin = std::ldexp(2.0, -kGridBits);
    const double radius = side == ArcSide::Chord ? r * (1 - nudge) - grid_margin
                                                 : r / std::cos(step * kPi / 360) * (1 + nudge) + grid_margin;
    std::vector<Point> chain;
    const int count = closed ? n : n + 1;
    for (int i = 0; i < count; ++i) {
      const RationalDirection* ray = (i == 0) ? first : (i == n ? last : nullptr);
      if (ray) {
        const double norm = std::hypot(ray->x.get_d(), ray->y.get_d());
        const double rho = side == ArcSide::Chord ? std::floor(std::ldexp(radius / norm, kGridBits))
                                                  : std::ceil(std::ldexp(radius / norm, kGridBits));
        chain.push_back(point_on_ray(*ray, std::ldexp(rho, -kGridBits)));
      } else {
        const double beta = (a + i * step) * kPi / 180;
        chain.push_back(Point(FT(on_grid(radius * std::cos(beta))), FT(on_grid(radius * std::sin(beta)))));
      }
    }
    bool ok = true;
    for (std::size_t i = 0; ok && i < chain.size(); ++i) {
      const bool has_next = closed || i + 1 < chain.size();
      if (!has_next) {
        if (side == ArcSide::Chord) ok = squared_norm(chain[i]) <= r2;
        break;
      }
      const Point& p = chain[i];
      const Point& q = chain[(i + 1) % chain.size()];
      ok = turns_left(p, q) && (side == ArcSide::Chord ? squared_norm(p) <= r2 : segment_outside(p, q, r2));
    }
    if (ok) return chain;
  }
  throw InternalError("could not certify an arc of radius " + std::to_string(r));
}

Polygon checked_polygon(std::vector<Point> vertices) {
  Polygon p(vertices.begin(), vertices.end());
  if (!p.is_simple() || p.orientation() != CGAL::COUNTERCLOCKWISE)
    throw InternalError("a certified sector polygon is not simple and counter-clockwise");
  return p;
}

/// The sector polygon between the rays d1 (bearing lo) and d2 (bearing hi), lo < hi < lo+360,
/// with an outer arc of radius rmax and an inner arc of radius rmin (or the apex if 0).
Polygon sector_polygon(double rmin, double rmax, double lo, double hi, const RationalDirection& d1,
                       const RationalDirection& d2, ArcSide outer_side, double tol) {
  std::vector<Point> v = arc_chain(rmax, lo, hi, &d1, &d2, outer_side, tol);
  if (rmin > 0) {
    const ArcSide inner_side = outer_side == ArcSide::Chord ? ArcSide::Tangent : ArcSide::Chord;
    std::vector<Point> inner = arc_chain(rmin, lo, hi, &d1, &d2, inner_side, tol);
    v.insert(v.end(), inner.rbegin(), inner.rend());
  } else {
    v.push_back(Point(0, 0));
  }
  return checked_polygon(std::move(v));
}

Polygon circle_polygon(double r, ArcSide side, double tol) {
  return checked_polygon(arc_chain(r, 0, 360, nullptr, nullptr, side, tol));
}

void check_ranges(double rmin, double rmax, double tol) {
  if (!(rmin >= 0 && rmax > rmin && std::isfinite(rmax)))
    throw InternalError("sector ranges must satisfy 0 ≤ rmin < rmax");
  if (!(tol > 0 && std::isfinite(tol))) throw Error("tol_m must be a positive number");
}

}  // namespace

InOut<PolygonSet> ring(double rmin_m, double rmax_m, double tol_m) {
  check_ranges(rmin_m, rmax_m, tol_m);
  // Inner: the chord polygon of the outer circle; outer: its tangent polygon.
  PolygonSet inner(circle_polygon(rmax_m, ArcSide::Chord, tol_m));
  PolygonSet outer(circle_polygon(rmax_m, ArcSide::Tangent, tol_m));
  if (rmin_m > 0) {
    // Inner: remove a hole that covers the small disk (tangent); outer: a hole inside it.
    inner.difference(circle_polygon(rmin_m, ArcSide::Tangent, tol_m));
    outer.difference(circle_polygon(rmin_m, ArcSide::Chord, tol_m));
  }
  return {InnerSet(std::move(inner)), OuterSet(std::move(outer))};
}

InOut<PolygonSet> annular_sector(double rmin_m, double rmax_m, const mpq_class& lo_deg,
                                 const mpq_class& hi_deg, double tol_m) {
  check_ranges(rmin_m, rmax_m, tol_m);
  if (hi_deg <= lo_deg) return {};
  const mpq_class aperture = hi_deg - lo_deg;
  if (aperture >= 360) return ring(rmin_m, rmax_m, tol_m);

  InOut<PolygonSet> r;
  const double slack = direction_slack_deg();
  const double lo = lo_deg.get_d(), hi = hi_deg.get_d();
  // Inner: rays certified just inside [lo, hi] (narrowed), chord outer arc, tangent inner arc.
  r.inner = InnerSet(
      PolygonSet(sector_polygon(rmin_m, rmax_m, lo, hi, certified_direction(lo_deg, AngleBound::Above),
                                certified_direction(hi_deg, AngleBound::Below), ArcSide::Chord, tol_m)));
  // Outer: rays certified just outside (widened), tangent outer arc, chord inner arc. When
  // the widened sector would (nearly) close on itself, the outer ring is a valid outer set.
  if (aperture.get_d() + 2 * slack >= 360 - 1e-3) {
    r.outer = ring(rmin_m, rmax_m, tol_m).outer;
  } else {
    r.outer = OuterSet(PolygonSet(
        sector_polygon(rmin_m, rmax_m, lo - slack, hi + slack, certified_direction(lo_deg, AngleBound::Below),
                       certified_direction(hi_deg, AngleBound::Above), ArcSide::Tangent, tol_m)));
  }
  return r;
}

InOut<Polygon> disk(const Point& centre, double radius_m, double tol_m) {
  check_ranges(0, radius_m, tol_m);
  const Vector shift = centre - Point(0, 0);
  auto moved = [&](const Polygon& p) {
    Polygon q;
    for (const Point& v : p.vertices()) q.push_back(v + shift);
    return q;
  };
  return {Inner<Polygon>(moved(circle_polygon(radius_m, ArcSide::Chord, tol_m))),
          Outer<Polygon>(moved(circle_polygon(radius_m, ArcSide::Tangent, tol_m)))};
}

}  // namespace revisit::geometry
