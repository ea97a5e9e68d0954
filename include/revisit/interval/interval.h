// revisit::interval — outward-rounded interval arithmetic for the paving reference module
// (DESIGN.md §4). No CGAL here: Boost.Interval for + − × ÷ √ and squares, MPFR directed
// rounding for sin/cos, and three-valued (Certainty) predicates for ranges and bearings.
//
// Angles: the box tests use DEGREES counter-clockwise from East (internal angle
// θ = 90° − heading_deg). Degrees, not radians, because the values users and the heading grid
// give (2.5° cells, 20° apertures) are exact doubles in degrees and never in radians; sin/cos
// of an exact degree value are bounded with MPFR's mpfr_sinu/mpfr_cosu (period 360), so no
// π is ever rounded. sin_bounds/cos_bounds take radians, for general use.
//
// No atan2: a bearing test "bearing(z) ∈ [φ1, φ2]" is done with the signs of cross products
// against certified enclosures of u(φ1), u(φ2) (DESIGN §4: interval atan2 is wrong on boxes
// that contain the origin or cross the ±180° cut; cross products have neither problem).
#pragma once

#include <boost/numeric/interval.hpp>
#include <cmath>
#include <type_traits>

#include "revisit/core/box.h"
#include "revisit/core/certainty.h"

namespace revisit::interval {

/// Boost.Interval rounding policy that rounds outward WITHOUT switching the FPU mode. Each
/// operation is computed rounded to nearest, then its exact error is obtained with an
/// error-free transformation (TwoSum for ± , fma for ×, ÷, √); the lower bound is moved one
/// ulp down only if the exact result is below the rounded one, the upper bound one ulp up
/// only if it is above. The result is the same as true directed rounding.
/// Why not rounded_arith_std: measured here (g++ 12, -O3, -frounding-math) that
/// `Interval(0.1) + Interval(0.2)` came out as the degenerate [0.30000000000000004]²: the
/// compiler merged the down and up sums across the fesetround calls (GCC bug 34678), so
/// the lower bound was rounded UP. This policy has no mode switch to lose.
/// Assumes the caller's FPU mode is the default round-to-nearest (it never changes it).
/// Underflow (|result| < 2^-960) and overflow are widened by one ulp unconditionally.
struct OutwardRounding {
  /// Required by Boost.Interval; no state to set up.
  void init() {}
  /// Conversion from double or float (exact).
  template <class U>
  double conv_down(const U& v) {
    static_assert(std::is_same_v<U, double> || std::is_same_v<U, float>,
                  "OutwardRounding converts only from double or float");
    return static_cast<double>(v);
  }
  /// Conversion from double or float (exact).
  template <class U>
  double conv_up(const U& v) {
    return conv_down(v);
  }
  /// x + y rounded down.
  double add_down(double x, double y) {
    const double s = x + y;
    return dn(s, sum_err(x, y, s));
  }
  /// x + y rounded up.
  double add_up(double x, double y) {
    const double s = x + y;
    return up(s, sum_err(x, y, s));
  }
  /// x − y rounded down.
  double sub_down(double x, double y) { return add_down(x, -y); }
  /// x − y rounded up.
  double sub_up(double x, double y) { return add_up(x, -y); }
  /// x · y rounded down.
  double mul_down(double x, double y) {
    const double p = x * y;
    return dn(p, mul_err(x, y, p));
  }
  /// x · y rounded up.
  double mul_up(double x, double y) {
    const double p = x * y;
    return up(p, mul_err(x, y, p));
  }
  /// x / y rounded down.
  double div_down(double x, double y) {
    const double q = x / y;
    return dn(q, div_err(x, y, q));
  }
  /// x / y rounded up.
  double div_up(double x, double y) {
    const double q = x / y;
    return up(q, div_err(x, y, q));
  }
  /// Midpoint rounded to nearest (Boost's median(); any value inside is fine).
  double median(double x, double y) { return x / 2 + y / 2; }
  /// √x rounded down (x ≥ 0).
  double sqrt_down(double x) {
    const double r = std::sqrt(x);
    return dn(r, sqrt_err(x, r));
  }
  /// √x rounded up (x ≥ 0).
  double sqrt_up(double x) {
    const double r = std::sqrt(x);
    return up(r, sqrt_err(x, r));
  }
  /// floor(x) (exact).
  double int_down(double x) { return std::floor(x); }
  /// ceil(x) (exact).
  double int_up(double x) { return std::ceil(x); }

 private:
  // Sign of (exact − rounded): −1, 0, +1, or 2 for "unknown" (underflow, overflow, NaN).
  static int sign_of(double e) { return e > 0 ? 1 : e < 0 ? -1 : 0; }
  static bool tiny_or_huge(double r) {
    const double a = std::fabs(r);
    return !(a < 1e300) || (a != 0 && a < 1e-289);
  }
  static int sum_err(double x, double y, double s) {
    if (tiny_or_huge(s) || tiny_or_huge(x) || tiny_or_huge(y)) return 2;
    const double bp = s - x;  // TwoSum (Knuth): exact error of s = x + y, round-to-nearest
    const double ap = s - bp;
    return sign_of((x - ap) + (y - bp));
  }
  static int mul_err(double x, double y, double p) {
    if (tiny_or_huge(p)) return p == 0 && (x == 0 || y == 0) ? 0 : 2;
    return sign_of(std::fma(x, y, -p));  // exact x·y − p
  }
  static int div_err(double x, double y, double q) {
    if (x == 0 && y != 0) return 0;
    if (tiny_or_huge(q) || tiny_or_huge(y) || tiny_or_huge(x)) return 2;
    // x − q·y is exact; x/y − q has its sign times the sign of y.
    return sign_of(std::fma(-q, y, x)) * (y > 0 ? 1 : -1);
  }
  static int sqrt_err(double x, double r) {
    if (x == 0) return 0;
    if (tiny_or_huge(r) || tiny_or_huge(x)) return 2;
    return sign_of(std::fma(-r, r, x));  // exact x − r²
  }
  static double dn(double r, int err) { return err == 0 || err == 1 ? r : std::nextafter(r, -HUGE_VAL); }
  static double up(double r, int err) { return err == 0 || err == -1 ? r : std::nextafter(r, HUGE_VAL); }
};

/// Interval policies: outward rounding as above; empty intervals allowed (NaN bounds).
using IntervalPolicies =
    boost::numeric::interval_lib::policies<OutwardRounding,
                                           boost::numeric::interval_lib::checking_base<double>>;

/// A closed interval of doubles [lower, upper], outward-rounded under + − × ÷ √ and square.
using Interval = boost::numeric::interval<double, IntervalPolicies>;

/// The paver's boxes: the one box type (core/box.h); a paver box's endpoints are exact doubles.
using revisit::Box;

/// A box of vectors as a pair of intervals (metres, or unitless for directions).
struct IVec2 {
  Interval x;
  Interval y;
};

/// The box as an interval vector (exact: its endpoints are doubles).
IVec2 to_ivec(const Box& b);
/// The point (x, y) as a degenerate interval vector (exact).
IVec2 to_ivec(double x, double y);
/// Enclosure of { a − b : a ∈ A, b ∈ B } (outward-rounded).
IVec2 operator-(const IVec2& a, const IVec2& b);
/// Enclosure of { a + b : a ∈ A, b ∈ B } (outward-rounded).
IVec2 operator+(const IVec2& a, const IVec2& b);
/// Enclosure of the cross product a.x·b.y − a.y·b.x over the boxes (outward-rounded).
Interval cross(const IVec2& a, const IVec2& b);
/// Enclosure of the dot product a.x·b.x + a.y·b.y over the boxes (outward-rounded).
Interval dot(const IVec2& a, const IVec2& b);
/// Enclosure of |z|² over the box (outward-rounded; square() is exact about sign changes).
Interval norm2(const IVec2& z);

/// Enclosure of [π]: MPFR's π rounded down and up to double.
Interval pi_bounds();
/// Enclosure of { sin t : t ∈ x }, x in radians. Endpoint values from MPFR with directed
/// rounding; interior extrema (t = π/2 + kπ) located with certified π bounds; width ≥ 2π or
/// |t| ≥ 2^52 gives [−1, 1].
Interval sin_bounds(const Interval& x_rad);
/// Enclosure of { cos t : t ∈ x }, x in radians (same method as sin_bounds).
Interval cos_bounds(const Interval& x_rad);
/// Enclosure of the unit vector u(φ) = (cos φ, sin φ), φ in degrees counter-clockwise from
/// East, the exact double φ_deg (MPFR cosu/sinu with period 360, directed rounding).
IVec2 unit_vector_deg(double phi_deg);

/// Three-valued AND: Inside if both are Inside, Outside if either is Outside.
Certainty both(Certainty a, Certainty b);
/// Three-valued OR: Inside if either is Inside, Outside if both are Outside.
Certainty either(Certainty a, Certainty b);
/// Three-valued NOT: swaps Inside and Outside.
Certainty negate(Certainty c);

/// Is |z| ∈ [rmin, rmax] (metres) for every z of the box (Inside), for none (Outside)?
/// rmin and rmax are exact doubles; their squares are rounded outward the safe way.
Certainty in_range(const IVec2& z, double rmin_m, double rmax_m);
/// in_range for the box of vectors b.
Certainty in_range(const Box& z, double rmin_m, double rmax_m);

/// The closed cone of directions { z : bearing(z) ∈ [φ1, φ2] (mod 360°) } ∪ {0}, degrees
/// counter-clockwise from East. φ1 and φ2 are each given as an exact sum of two doubles
/// (e.g. θb − θ3), evaluated exactly in MPFR, so no angle is ever rounded; the apex (z = 0)
/// belongs to the closed cone. Width φ2 − φ1 < 0: empty; ≥ 360°: the whole plane.
class BearingRange {
 public:
  /// Bearings [from_base + from_offset, to_base + to_offset], degrees CCW from East.
  BearingRange(double from_base_deg, double from_offset_deg, double to_base_deg, double to_offset_deg);
  /// Bearings [from_deg, to_deg], degrees CCW from East (exact doubles).
  static BearingRange between(double from_deg, double to_deg);
  /// Is bearing(z) in the range for every z of the box (Inside), for none (Outside)?
  Certainty contains(const IVec2& z) const;
  /// contains() for a box of vectors.
  Certainty contains(const Box& z) const;
  /// True when the range is empty (width < 0).
  bool is_empty() const { return kind_ == Kind::Empty; }
  /// True when the range is every direction (width ≥ 360°).
  bool is_full() const { return kind_ == Kind::Full; }

 private:
  enum class Kind { Empty, Narrow, Convex, Reflex, Full };
  Kind kind_ = Kind::Empty;
  IVec2 u1_;  // enclosure of u(φ1)
  IVec2 u2_;  // enclosure of u(φ2)
};

}  // namespace revisit::interval
