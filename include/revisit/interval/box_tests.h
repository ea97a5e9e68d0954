// revisit::interval — box tests of the paper's sets, written from their DEFINITIONS (eq. 3
// and eq. 8 of the paper, DESIGN.md §2.2), not from the polygon code they cross-check.
//
// Conventions: metres in the local ENU frame (x East, y North); angles in DEGREES
// counter-clockwise from East (internal angle θ = 90° − heading_deg), because the cell ends
// and apertures the user gives are exact doubles in degrees. A pose is (x, y, θ).
// Visibility area (eq. 3): V(x, y, θ) = { z : |z − (x, y)| ∈ [Rmin, Rmax] and
//   bearing(z − (x, y)) − θ ∈ [−θ3, θ3] (mod 360°) }, θ3 = half aperture ≤ 180° (full ring).
// Every test returns Inside only when the whole closed box is PROVEN in the set and Outside
// only when the box is PROVEN disjoint from it (outward-rounded intervals, MPFR directions);
// anything else is Unknown.
#pragma once

#include <vector>

#include "revisit/core/map.h"
#include "revisit/interval/paver.h"

namespace revisit::interval {

/// A vehicle pose: position in metres, θ in degrees CCW from East (= 90° − heading_deg).
struct Pose {
  double x_m = 0;
  double y_m = 0;
  double theta_deg = 0;
};

/// A heading cell Θ = [θa, θb], degrees CCW from East, θa ≤ θb (exact doubles).
struct HeadingCell {
  double theta_a_deg = 0;
  double theta_b_deg = 0;
};

/// Which heading quantifier a registration slice uses over its cell.
enum class Quantifier {
  ForAll,  ///< P_in: one point of B is detected at EVERY heading of the cell
  Exists,  ///< P_out: some point of B is detected at SOME heading of the cell
};

/// Box test of z ∈ V(pose) (eq. 3), boxes of seabed points z.
/// Throws revisit::Error on an invalid sensor (need 0 ≤ Rmin < Rmax, 0 ≤ θ3 ≤ 180).
BoxTest visibility(const Sensor& sensor, const Pose& pose);

/// Box test of the registration slice of a point landmark b over a heading cell, boxes of
/// positions p. ForAll (P_in): b ∈ V(p, θ) for every θ of the cell ⟺ |b − p| ∈ [Rmin, Rmax]
/// and bearing(b − p) ∈ [θb − θ3, θa + θ3] (empty when θb − θa > 2θ3; every direction when
/// θ3 = 180°). Exists (P_out): for some θ ⟺ bearing(b − p) ∈ [θa − θ3, θb + θ3].
BoxTest point_slice(const Sensor& sensor, const Vec2& landmark, const HeadingCell& cell,
                    Quantifier quantifier);

/// Box test of the registration slice of a polygon landmark B (simple, ≥ 3 vertices), boxes
/// of positions p: the set { p : ∃ z ∈ B, z ∈ V(p, θ) for every θ of the cell } (ForAll,
/// DESIGN §2.2's P_in = B ⊕ (−S_in): ONE point of B seen at all headings; a subset of
/// "some point of B at each heading") or { p : ∃ z ∈ B, ∃ θ of the cell, z ∈ V(p, θ) }
/// (Exists, P_out). The ∃z is decided by bisecting B's bounding box (see exists-over-region
/// in box_tests.cpp): Inside needs a vertex of B or a sub-box proven inside B that is seen
/// from every p of the box; Outside needs every sub-box that may meet B unseen from all p.
/// Throws revisit::Error on an invalid polygon (fewer than 3 vertices, not finite, zero area).
BoxTest polygon_slice(const Sensor& sensor, const std::vector<Vec2>& polygon, const HeadingCell& cell,
                      Quantifier quantifier);

/// Box test of the registration slice of a point landmark whose true position b' is anywhere
/// in the disk(b, error_m): ForAll (P_in) = { p : every b' of the disk is detected at every
/// heading }, Exists (P_out) = { p : some b' of the disk is detected at some heading }.
/// error_m = 0 gives point_slice.
BoxTest uncertain_point_slice(const Sensor& sensor, const Vec2& landmark, double error_m,
                              const HeadingCell& cell, Quantifier quantifier);

/// Box test of the registration slice of a map landmark: point_slice,
/// uncertain_point_slice or polygon_slice. Throws revisit::Error for a polygon with a
/// position error (not supported by the reference).
BoxTest slice(const Sensor& sensor, const Landmark& landmark, const HeadingCell& cell, Quantifier quantifier);

/// Box test of the 2-D projection A2D (range-only ring, paper eq. 38): positions p with
/// ∃ z ∈ B, |z − p| ∈ [Rmin, Rmax]; B a point, a point with a position error (∃ b' in the
/// disk), or a polygon. Throws revisit::Error for a polygon with a position error.
BoxTest a2d(const Sensor& sensor, const Landmark& landmark);

/// Where the closed box q lies with respect to the closed polygon B (simple, any
/// orientation): Inside if q ⊆ B, Outside if q ∩ B = ∅ (both proven: q meets no edge of B,
/// decided with outward-rounded segment–box tests, and the winding number of a corner of q
/// is decided with certified orientation signs), Unknown otherwise.
Certainty polygon_contains(const std::vector<Vec2>& polygon, const Box& q);

}  // namespace revisit::interval
