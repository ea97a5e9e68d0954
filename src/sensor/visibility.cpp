#include "revisit/sensor/visibility.h"

#include <algorithm>

#include "revisit/geometry/polygon_ops.h"
#include "revisit/geometry/shapes.h"

namespace revisit::sensor {
namespace {

/// An inner shape whose inner radius is raised to the apex margin, with the outer shape of
/// the true radii: `make(rmin)` builds the pair for an inner radius.
template <class Make>
InOut<PolygonSet> away_from_apex(const Sensor& sensor, double apex_margin_m, Make make) {
  InOut<PolygonSet> v = make(sensor.range_min_m);
  const double inner_rmin = std::max(sensor.range_min_m, apex_margin_m);
  if (inner_rmin > sensor.range_min_m) {
    v.inner = inner_rmin < sensor.range_max_m ? make(inner_rmin).inner : InnerSet();
  }
  return v;
}

InOut<PolygonSet> moved(InOut<PolygonSet> v, const Point& position) {
  const Vector shift = position - Point(0, 0);
  // A translation is an exact isometry: each side stays its side.
  return {InnerSet(geometry::translated(v.inner, shift)), OuterSet(geometry::translated(v.outer, shift))};
}

}  // namespace

InOut<PolygonSet> sector_at_origin(const Sensor& sensor, const mpq_class& lo_deg, const mpq_class& hi_deg,
                                   double tol_m, double apex_margin_m) {
  return away_from_apex(sensor, apex_margin_m, [&](double rmin) {
    return geometry::annular_sector(rmin, sensor.range_max_m, lo_deg, hi_deg, tol_m);
  });
}

InOut<PolygonSet> visibility_area(const Sensor& sensor, const Point& position, const mpq_class& heading_deg,
                                  double tol_m, double apex_margin_m) {
  const mpq_class half(sensor.half_aperture_deg);  // exact: a double is a rational
  return moved(sector_at_origin(sensor, heading_deg - half, heading_deg + half, tol_m, apex_margin_m),
               position);
}

InOut<PolygonSet> range_ring(const Sensor& sensor, const Point& position, double tol_m,
                             double apex_margin_m) {
  return moved(away_from_apex(sensor, apex_margin_m,
                              [&](double rmin) { return geometry::ring(rmin, sensor.range_max_m, tol_m); }),
               position);
}

}  // namespace revisit::sensor
