#include "revisit/registration/registration.h"

#include <algorithm>

#include "revisit/geometry/polygon_ops.h"
#include "revisit/geometry/shapes.h"
#include "revisit/sensor/visibility.h"

namespace revisit::registration {
namespace {

using geometry::exact_point;

/// B ⊕ (−S): the positions x with (x + S) ∩ B ≠ ∅. For a point landmark b it is the
/// translate b − S; for a polygon, an exact Minkowski sum with the reflected sector.
PolygonSet positions_seeing(const Landmark& landmark, const PolygonSet& sector) {
  const PolygonSet reversed = geometry::reflected(sector);
  if (landmark.is_point())
    return geometry::translated(reversed, exact_point(landmark.shape.front()) - Point(0, 0));
  return geometry::minkowski_sum(reversed, geometry::make_polygon(landmark.shape));
}

/// B ⊕ disk(r) \ ⋂_v disk(v, ρ): positions with some point of B at a distance in [ρ, r].
/// Exact decomposition of B ⊕ ring for a connected B: the distance from x to the points of
/// B takes every value between min and max, and the max is reached at a vertex. It avoids
/// Minkowski sums of polygons with holes (CGAL has had hole bugs there).
PolygonSet ring_sweep(const Landmark& landmark, double rho, double r, bool inner, double tol) {
  const bool point = landmark.is_point();
  const Point first = exact_point(landmark.shape.front());
  // Inner: the small disk of the outer radius, the removed disks the outer polygons
  // (remove more); outer: the other way round.
  PolygonSet reach;
  if (point) {
    const auto d = geometry::disk(first, r, tol);
    reach = PolygonSet(inner ? d.inner.get() : d.outer.get());
  } else {
    const auto d = geometry::disk(Point(0, 0), r, tol);
    reach = geometry::minkowski_sum(PolygonSet(geometry::make_polygon(landmark.shape)),
                                    inner ? d.inner.get() : d.outer.get());
  }
  if (rho <= 0) return reach;
  PolygonSet too_close;
  bool started = false;
  for (const Vec2& v : landmark.shape) {
    const auto d = geometry::disk(exact_point(v), rho, tol);
    const PolygonSet disk_set(inner ? d.outer.get() : d.inner.get());
    too_close = started ? geometry::intersection(too_close, disk_set) : disk_set;
    started = true;
  }
  return geometry::difference(reach, too_close);
}

}  // namespace

PolygonSet landmark_shape(const Landmark& landmark) {
  if (landmark.is_point()) return PolygonSet();
  return PolygonSet(geometry::make_polygon(landmark.shape));
}

SliceSectors slice_sectors(const Sensor& sensor, const HeadingCell& cell, double position_error_m,
                           double tol_m, double apex_margin_m) {
  const mpq_class half(sensor.half_aperture_deg);
  const double e = position_error_m;
  SliceSectors sectors;
  // P_in: a bearing in [θb − θ3, θa + θ3] is inside V for every heading of the cell.
  // The sector is empty when the cell is wider than the aperture.
  InOut<PolygonSet> every =
      sensor::sector_at_origin(sensor, cell.hi_deg - half, cell.lo_deg + half, tol_m, apex_margin_m);
  // A position error e: the landmark must be seen wherever it is, so the sector shrinks by
  // a disk of radius e — erode_inner keeps less than the true erosion (inner side).
  sectors.every = e > 0 ? InnerSet(geometry::erode_inner(every.inner, e, tol_m)) : every.inner;
  // P_out: a bearing in [θa − θ3, θb + θ3] is inside V for some heading of the cell.
  InOut<PolygonSet> some = sensor::sector_at_origin(sensor, cell.lo_deg - half, cell.hi_deg + half, tol_m);
  // The landmark may be anywhere within e: the sector grows by a disk (outer side).
  sectors.some = e > 0 ? OuterSet(geometry::dilate_outer(some.outer, e, tol_m)) : some.outer;
  return sectors;
}

InOut<PolygonSet> registration_slice(const Landmark& landmark, const SliceSectors& sectors) {
  InOut<PolygonSet> result;
  // positions_seeing reads the sectors (it sums their reflections): a cache's stay as they are.
  if (!sectors.every->is_empty()) result.inner = InnerSet(positions_seeing(landmark, sectors.every.get()));
  if (!sectors.some->is_empty()) result.outer = OuterSet(positions_seeing(landmark, sectors.some.get()));
  return result;
}

InOut<PolygonSet> registration_slice(const Sensor& sensor, const Landmark& landmark, const HeadingCell& cell,
                                     double tol_m, double apex_margin_m) {
  return registration_slice(landmark,
                            slice_sectors(sensor, cell, landmark.position_error_m, tol_m, apex_margin_m));
}

InOut<PolygonSet> projection_2d(const Sensor& sensor, const Landmark& landmark, double tol_m,
                                double apex_margin_m) {
  const double e = landmark.position_error_m;
  const double rmin = sensor.range_min_m, rmax = sensor.range_max_m;
  InOut<PolygonSet> result;
  // Wherever the landmark truly is (within e), it is within [Rmin + e, Rmax − e] of the
  // charted shape's ring sweep: inner (and never nearer than the apex margin: at distance 0
  // there is no detection). It may be seen from anywhere within the ring sweep with
  // [Rmin − e, Rmax + e]: outer.
  const double inner_rmin = std::max(rmin + e, apex_margin_m);
  if (rmax - e > inner_rmin) result.inner = InnerSet(ring_sweep(landmark, inner_rmin, rmax - e, true, tol_m));
  result.outer = OuterSet(ring_sweep(landmark, std::max(0.0, rmin - e), rmax + e, false, tol_m));
  return result;
}

}  // namespace revisit::registration
