// Certified curved shapes as exact polygons: annular sectors, rings and disks.
// Each comes as a pair inner ⊆ true shape ⊆ outer. Arcs are replaced by chords (vertices
// inside the circle) on the side that must shrink and by tangent segments (outside the
// circle) on the side that must grow; the sagitta of every piece is ≤ tol_m. Straight edges
// follow certified rational directions (narrowed for inner, widened for outer). Every
// vertex is a small dyadic rational and every containment is checked exactly.
#pragma once

#include <gmpxx.h>

#include "revisit/core/certainty.h"
#include "revisit/core/kernel.h"

namespace revisit::geometry {

/// The annular sector {z : |z| ∈ [rmin, rmax], bearing(z) ∈ [lo_deg, hi_deg]} centred at
/// the origin; bearings in degrees counter-clockwise from East; 0 < hi − lo ≤ 360 (360: a
/// ring); 0 ≤ rmin < rmax. An empty interval (hi ≤ lo) gives an empty pair.
InOut<PolygonSet> annular_sector(double rmin_m, double rmax_m, const mpq_class& lo_deg,
                                 const mpq_class& hi_deg, double tol_m);

/// The ring {z : |z| ∈ [rmin, rmax]} centred at the origin (a polygon with a hole when
/// rmin > 0): the range-only sensor of method 2.
InOut<PolygonSet> ring(double rmin_m, double rmax_m, double tol_m);

/// The closed disk of radius r centred at `centre`: inner (chords) and outer (tangents).
InOut<Polygon> disk(const Point& centre, double radius_m, double tol_m);

}  // namespace revisit::geometry
