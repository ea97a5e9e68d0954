// The map file as the in-the-loop simulators see it: every landmark, target and obstacle in the
// helm's x/y (MOOSGeodesy's UTM grid around LatOrigin/LongOrigin, as pHelmIvP's neighbours
// built with USE_UTM use it; the map's own metres for a map without an origin). The test's
// truth: it does not go through revisit's conversions (GeographicLib), so the exporter's
// departure points are checked against the vendored geodesy.
#pragma once

#include <string>
#include <vector>

namespace revisit_moos {

struct Point {
  double x = 0, y = 0;
};

/// A landmark, target or obstacle of the map, in the helm frame.
struct Object {
  std::string id;
  std::string kind;                                   ///< "landmark", "target" or "obstacle"
  std::vector<Point> points;                          ///< one point, or a polygon's vertices
  Point reference() const { return points.front(); }  ///< charted point or first vertex
};

struct Sonar {
  double range_min_m = 0, range_max_m = 0, half_aperture_deg = 0;
};

struct World {
  std::vector<Object> objects;
  Sonar sonar;
  Point start;
  bool geo = false;
  /// The grid azimuth of true north at the origin (degrees clockwise from the helm's y axis):
  /// a heading A on the grid is A − north_grid_deg true.
  double north_grid_deg = 0;
  double heading_error_deg = 0, speed_mps = 1, speed_error = 0;
  const Object* find(const std::string& id) const;
};

/// Reads `map_path` (revisit's map JSON) and puts it in the helm frame around (lat, lon);
/// throws std::runtime_error with the file and the key on anything it cannot place.
World read_world(const std::string& map_path, double lat_origin, double lon_origin);

/// Degrees to [0, 360).
double wrap360(double d);
/// Signed a − b in (−180, 180].
double angle_diff(double a, double b);

}  // namespace revisit_moos
