// The forward-looking sonar's visibility area (paper eq. 3) and the range-only ring of
// method 2, as certified polygon pairs in the local frame.
#pragma once

#include <gmpxx.h>

#include "revisit/core/certainty.h"
#include "revisit/core/kernel.h"
#include "revisit/core/map.h"

namespace revisit::sensor {

// A point at distance 0 has no bearing and is not a detection: every inner set below keeps
// at least `apex_margin_m` away from the sonar (its inner radius is max(Rmin, apex_margin_m));
// the outer sets keep the apex. With Rmin ≥ apex_margin_m nothing changes.

/// V(x) of eq. 3 at `position` and internal heading `heading_deg` (degrees counter-
/// clockwise from East): {z : |z − x| ∈ [Rmin, Rmax], bearing(z − x) − θ ∈ [−θ3, θ3]}.
InOut<PolygonSet> visibility_area(const Sensor& sensor, const Point& position, const mpq_class& heading_deg,
                                  double tol_m, double apex_margin_m = kDefaultMargin_m);

/// The range-only ring {z : |z − x| ∈ [Rmin, Rmax]} at `position` (method 2's sensor).
InOut<PolygonSet> range_ring(const Sensor& sensor, const Point& position, double tol_m,
                             double apex_margin_m = kDefaultMargin_m);

/// V at the origin for bearings [lo_deg, hi_deg] (used by the registration maps, which
/// need the sector of a whole heading cell rather than of one heading).
InOut<PolygonSet> sector_at_origin(const Sensor& sensor, const mpq_class& lo_deg, const mpq_class& hi_deg,
                                   double tol_m, double apex_margin_m = kDefaultMargin_m);

}  // namespace revisit::sensor
