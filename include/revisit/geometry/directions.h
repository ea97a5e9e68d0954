// Certified rational directions: rational vectors whose angle is certified to lie just
// below or just above a given angle, via MPFR directed rounding. No CGAL in this header.
#pragma once

#include <gmpxx.h>

namespace revisit::geometry {

/// Which side of the requested angle the direction's angle must lie on.
enum class AngleBound {
  Below,  ///< angle(v) ∈ [angle − slack, angle): the direction turns clockwise of it
  Above,  ///< angle(v) ∈ (angle, angle + slack]: counter-clockwise of it
};

/// A (non-unit) rational vector with dyadic coordinates of about 32 bits, |v| ≈ 1.
struct RationalDirection {
  mpq_class x;
  mpq_class y;
};

/// Largest distance, in degrees, between a certified direction and its requested angle.
double direction_slack_deg();

/// A rational vector whose angle (internal convention: degrees counter-clockwise from East)
/// is certified strictly on the `bound` side of `angle_deg`, within direction_slack_deg().
/// Certified with MPFR: sin and cos of the angle are enclosed with directed rounding, and
/// the sign of the cross product with the candidate is proven from those enclosures.
RationalDirection certified_direction(const mpq_class& angle_deg, AngleBound bound);

}  // namespace revisit::geometry
