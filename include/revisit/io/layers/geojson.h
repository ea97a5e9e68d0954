// revisit::io::layers GeoJSON — a FeatureCollection builder for local-metre layers (DESIGN.md §1, §6):
// coordinates are local ENU metres [x, y], and the collection says so with a top-level
// "revisit:frame": "local-enu-metres" member (plus "revisit:origin" when the map has one).
// Polygons are written with closed rings, counter-clockwise exteriors and clockwise holes
// (RFC 7946 winding), whatever the winding they were given in. With a geodetic origin the same
// collection is also written as an RFC 7946 file in WGS-84 [lon, lat] (write_layers).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "revisit/core/map.h"
#include "revisit/core/plain_polygon.h"

namespace revisit::io::files {
class OutputDir;
}  // namespace revisit::io::files

namespace revisit::io::layers {

/// A feature property value: a string, an integer or a real number. Implicit from string
/// literals and arithmetic types, so that `{{"layer", "regmap"}, {"heading_deg", 45.0}}` works.
class PropertyValue {
 public:
  /// A string value.
  PropertyValue(std::string value) : value_(std::move(value)) {}
  /// A string value from a literal (not a bool, which a pointer would otherwise become).
  PropertyValue(const char* value) : value_(std::string(value)) {}
  /// A real value; NaN and infinities are written as null (JSON has no literal for them).
  PropertyValue(double value) : value_(value) {}
  /// An integer value (counts, indices).
  template <class T, std::enable_if_t<std::is_integral_v<T> && !std::is_same_v<T, bool>, int> = 0>
  PropertyValue(T value) : value_(static_cast<std::int64_t>(value)) {}

  /// The stored alternative.
  const std::variant<std::string, double, std::int64_t>& value() const { return value_; }

 private:
  std::variant<std::string, double, std::int64_t> value_;
};

/// Feature properties in the order they are written (layer, side, landmark_id, heading_deg,
/// cell_deg, from, to, label… — DESIGN.md §6; callers may add any key).
using Properties = std::vector<std::pair<std::string, PropertyValue>>;

/// A GeoJSON FeatureCollection in local ENU metres.
class FeatureCollection {
 public:
  /// An empty collection.
  FeatureCollection() = default;

  /// Names the collection (GIS tools show it as the layer name).
  void set_name(std::string name) { name_ = std::move(name); }
  /// Records the geodetic origin of the local frame as the "revisit:origin" member.
  void set_origin(const GeoOrigin& origin) { origin_ = origin; }
  /// Records the map's sonar as the "revisit:sensor" member (range_min_m, range_max_m,
  /// half_aperture_deg), so that a viewer can draw its sector.
  void set_sensor(const Sensor& sensor) { sensor_ = sensor; }

  /// Adds a MultiPolygon feature (metres); an empty set gives an empty MultiPolygon. Throws
  /// revisit::Error for a ring of fewer than 3 vertices or a non-finite coordinate.
  void add_polygon_set(const PlainPolygonSet& set, Properties properties);
  /// Adds a Point feature (metres).
  void add_point(const Vec2& point, Properties properties);
  /// Adds a LineString feature (metres, at least 2 points).
  void add_line(const std::vector<Vec2>& points, Properties properties);

  /// Number of features added.
  std::size_t size() const { return features_.size(); }

  /// The GeoJSON text (coordinates round-trip to the same doubles).
  std::string to_string() const;

  /// The same features as RFC 7946 GeoJSON: WGS-84 [lon, lat] through the local frame at
  /// `origin` (io/geodesy/geo.h), rings closed with counter-clockwise exteriors and clockwise holes
  /// in lon/lat, no "revisit:frame"/"revisit:origin" members. Coordinates keep full double
  /// precision (1e-14°, nanometres), so a reader gets the local metres back within 1 mm.
  /// Throws revisit::Error if a point is farther than 1000 km from the origin or a geometry
  /// crosses the antimeridian (RFC 7946 §3.1.9 wants it cut there; use the local layer).
  std::string to_rfc7946(const GeoOrigin& origin) const;

 private:
  enum class Kind { MultiPolygon, Point, LineString };
  struct Feature {
    Kind kind;
    std::vector<std::vector<std::vector<Vec2>>> polygons;  ///< closed, oriented rings
    std::vector<Vec2> points;                              ///< Point or LineString
    Properties properties;
  };

  /// The collection with `header` (the opening brace and top-level members) and every
  /// position mapped by `position`; `geographic` adds the antimeridian check.
  std::string serialise(const std::string& header, const std::function<Vec2(const Vec2&)>& position,
                        bool geographic) const;

  std::string name_;
  std::optional<GeoOrigin> origin_;
  std::optional<Sensor> sensor_;
  std::vector<Feature> features_;
};

/// The texts of a layer file: in local metres, and in RFC 7946 (WGS-84) when `origin` is
/// given — unless the layers cannot be drawn there (FeatureCollection::to_rfc7946 throws: the
/// antimeridian, a pole), which `wgs84_refused` then says.
struct LayerTexts {
  std::string local;
  std::optional<std::string> wgs84;
  std::string wgs84_refused;
};
LayerTexts layer_texts(const FeatureCollection& layers, const std::optional<GeoOrigin>& origin);

/// Writes `<stem>.local.geojson` (local metres) and, when `origin` is given, `<stem>.geojson`
/// (RFC 7946, WGS-84) into `out` (committed with the other files of the run); returns the
/// file names written. Where the WGS-84 copy cannot be drawn (FeatureCollection::to_rfc7946
/// throws: the antimeridian, a pole) it is skipped with a warning on stderr.
std::vector<std::string> write_layers(files::OutputDir& out, const std::string& stem,
                                      const FeatureCollection& layers,
                                      const std::optional<GeoOrigin>& origin);

}  // namespace revisit::io::layers
