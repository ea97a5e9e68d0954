// revisit units — the ONE place where user headings (degrees clockwise from North, the
// compass convention of DESIGN.md §1) become internal angles (degrees counter-clockwise from
// East, the paper's θ) and back, and where degrees become radians. Header-only. The exact
// conversions use rationals so that no rounding sneaks in at the boundary (every finite
// double is a rational, and θ = 90 − ψ is exact); the `_approx` ones are plain doubles, for
// the simulator's raw model and for figures and layers (never to decide anything certified).
#pragma once

#include <gmpxx.h>

#include <cmath>
#include <string>

#include "revisit/core/error.h"

namespace revisit {

/// π, for the double conversions between degrees and radians.
inline constexpr double kPi = 3.14159265358979323846;

namespace detail {

/// Floor of a rational as an integer rational (GMP's mpz_fdiv_q rounds towards −∞).
inline mpq_class floor_rational(const mpq_class& q) {
  mpz_class quotient;
  mpz_fdiv_q(quotient.get_mpz_t(), q.get_num_mpz_t(), q.get_den_mpz_t());
  return mpq_class(quotient);
}

/// The double nearest to q (mpq_get_d alone truncates towards zero).
inline double nearest_double(const mpq_class& q) {
  const double truncated = q.get_d();
  const double away = std::nextafter(truncated, sgn(q) < 0 ? -HUGE_VAL : HUGE_VAL);
  if (!std::isfinite(away)) return truncated;
  const mpq_class error_truncated = abs(q - mpq_class(truncated));
  const mpq_class error_away = abs(mpq_class(away) - q);
  return error_away < error_truncated ? away : truncated;
}

}  // namespace detail

/// Internal angle θ (degrees counter-clockwise from East) of a user heading ψ (degrees
/// clockwise from North): exactly 90 − ψ, normalised to (−180, 180] (so 270 → 180, 0 → 90).
/// Any finite ψ is accepted (−90 ≡ 270); throws revisit::Error for NaN or infinity.
inline mpq_class internal_angle_deg(double heading_deg) {
  if (!std::isfinite(heading_deg))
    throw Error(Parameter{"heading_deg"},
                "not a finite number; give a heading in degrees clockwise from North");
  mpq_class theta = mpq_class(90) - mpq_class(heading_deg);  // mpq_class(double) is exact
  // θ − 360·⌈(θ − 180)/360⌉ lies in (−180, 180]; ⌈a⌉ = −⌊−a⌋.
  const mpq_class turns = -detail::floor_rational(-(theta - 180) / 360);
  theta -= 360 * turns;
  theta.canonicalize();
  return theta;
}

/// User heading ψ = 90 − θ (degrees clockwise from North, normalised to [0, 360)) of an exact
/// internal angle θ (degrees counter-clockwise from East), rounded to the nearest double
/// (exact when ψ is a double, so headings round-trip).
inline double heading_deg_from_internal(const mpq_class& internal_deg) {
  mpq_class psi = mpq_class(90) - internal_deg;
  psi -= 360 * detail::floor_rational(psi / 360);  // exact reduction into [0, 360)
  psi.canonicalize();
  const double heading = detail::nearest_double(psi);
  // A value just below 360 may round up to 360.0 as a double: that is North, i.e. 0.
  return heading >= 360.0 ? 0.0 : heading;
}

/// Radians of an angle in degrees (doubles: `deg · π / 180`, in that order).
inline double radians(double deg) { return deg * kPi / 180; }

/// Degrees of an angle in radians (doubles: `rad · 180 / π`, in that order).
inline double degrees(double rad) { return rad * 180 / kPi; }

/// Internal angle θ = 90 − ψ (degrees counter-clockwise from East) of a user heading ψ
/// (degrees clockwise from North), in doubles and not normalised: the simulator's raw model.
inline double internal_angle_deg_approx(double heading_deg) { return 90 - heading_deg; }

/// User heading ψ = 90 − θ normalised to [0, 360) (degrees clockwise from North) of an internal
/// angle θ in doubles (degrees counter-clockwise from East): for layers and figures.
inline double heading_deg_from_internal_approx(double internal_deg) {
  return std::fmod(std::fmod(90 - internal_deg, 360) + 360, 360);
}

}  // namespace revisit
