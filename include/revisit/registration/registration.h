// Registration maps (paper §III, eq. 8 and 13; DESIGN.md §2.2): the positions from which the
// sonar detects a landmark, as certified polygon pairs — per heading cell (slices) and
// projected over all headings (A2D, method 2).
#pragma once

#include <gmpxx.h>

#include "revisit/core/certainty.h"
#include "revisit/core/kernel.h"
#include "revisit/core/map.h"

namespace revisit::registration {

/// A cell of internal headings [lo_deg, hi_deg] (degrees counter-clockwise from East).
struct HeadingCell {
  mpq_class lo_deg;
  mpq_class hi_deg;
};

/// The landmark's charted shape as an exact set (a polygon; empty for a point landmark).
PolygonSet landmark_shape(const Landmark& landmark);

/// The registration slice of `landmark` over `cell`:
///  * inner ⊆ P_in(Θ)  = {x : for EVERY heading of the cell, V(x, θ) meets the landmark,
///                         wherever it truly is within its position error};
///  * outer ⊇ P_out(Θ) = {x : for SOME heading of the cell, V(x, θ) may meet it}.
/// P_in = B ⊕ (−S), S the sector of bearings [θb − θ3, θa + θ3] (empty if the cell is wider
/// than the aperture); P_out = B ⊕ (−S'), S' of bearings [θa − θ3, θb + θ3]. A position
/// error e erodes S by a disk (inner) or dilates it (outer).
/// The inner side keeps `apex_margin_m` away from the sonar (sensor/visibility.h).
InOut<PolygonSet> registration_slice(const Sensor& sensor, const Landmark& landmark, const HeadingCell& cell,
                                     double tol_m, double apex_margin_m = kDefaultMargin_m);

/// The sectors of registration_slice at the origin: S eroded and S' dilated by the position
/// error e. The same for every landmark with that error over that cell, so a cache can build
/// them once for all of them (a polygon's slice is a Minkowski sum with them).
struct SliceSectors {
  InnerSet every;  ///< ⊆ S ⊖ disk(e): seen for every heading of the cell
  OuterSet some;   ///< ⊇ S' ⊕ disk(e): seen for some heading
};
SliceSectors slice_sectors(const Sensor& sensor, const HeadingCell& cell, double position_error_m,
                           double tol_m, double apex_margin_m = kDefaultMargin_m);
/// registration_slice from the sectors of the landmark's position error (read, not changed).
InOut<PolygonSet> registration_slice(const Landmark& landmark, const SliceSectors& sectors);

/// A2D (eq. 38): positions from which the landmark is within [Rmin, Rmax] at some bearing
/// (the range-only ring of method 2): A2D = B ⊕ (−Ring). The inner side keeps the landmark
/// at least `apex_margin_m` away (a landmark at distance 0 is not seen).
InOut<PolygonSet> projection_2d(const Sensor& sensor, const Landmark& landmark, double tol_m,
                                double apex_margin_m = kDefaultMargin_m);

}  // namespace revisit::registration
