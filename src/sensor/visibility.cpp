#include "revisit/sensor/visibility.h"

#include "revisit/geometry/polygon_ops.h"
#include "revisit/geometry/shapes.h"

namespace revisit::sensor {

InOut<PolygonSet> sector_at_origin(const Sensor& sensor, const mpq_class& lo_deg,
                                   const mpq_class& hi_deg, double tol_m) {
  return geometry::annular_sector(sensor.range_min_m, sensor.range_max_m, lo_deg, hi_deg, tol_m);
}

InOut<PolygonSet> visibility_area(const Sensor& sensor, const Point& position,
                                  const mpq_class& heading_deg, double tol_m) {
  const mpq_class half(sensor.half_aperture_deg);  // exact: a double is a rational
  InOut<PolygonSet> v = sector_at_origin(sensor, heading_deg - half, heading_deg + half, tol_m);
  const Vector shift = position - Point(0, 0);
  return {geometry::translated(v.inner, shift), geometry::translated(v.outer, shift)};
}

InOut<PolygonSet> range_ring(const Sensor& sensor, const Point& position, double tol_m) {
  InOut<PolygonSet> r = geometry::ring(sensor.range_min_m, sensor.range_max_m, tol_m);
  const Vector shift = position - Point(0, 0);
  return {geometry::translated(r.inner, shift), geometry::translated(r.outer, shift)};
}

}  // namespace revisit::sensor
