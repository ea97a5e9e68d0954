#include "revisit/io/layers/geojson.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>

#include "revisit/core/error.h"
#include "revisit/core/plain_geometry.h"
#include "revisit/io/files/output.h"
#include "revisit/io/geodesy/geo.h"

namespace revisit::io::layers {
namespace {

// ordered_json keeps the GeoJSON reading order (type first), friendlier to people.
using json = nlohmann::ordered_json;

void check_finite(const Vec2& p, const char* what) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y))
    throw Error(std::string("GeoJSON ") + what +
                ": a coordinate is not finite; this is a bug in the caller (only finite "
                "metres can be written)");
}

/// A ring with the requested winding, closed (first vertex repeated, RFC 7946 §3.1.6).
std::vector<Vec2> closed_ring(std::vector<Vec2> ring, bool counter_clockwise) {
  if (ring.size() >= 2 && ring.front().x == ring.back().x && ring.front().y == ring.back().y)
    ring.pop_back();  // tolerate an already closed ring
  if (ring.size() < 3)
    throw Error("GeoJSON polygon: a ring has " + std::to_string(ring.size()) +
                " distinct vertices, at least 3 are needed; this is a bug in the caller");
  for (const Vec2& p : ring) check_finite(p, "polygon");
  const double area = twice_signed_area(ring);
  if ((counter_clockwise && area < 0) || (!counter_clockwise && area > 0))
    std::reverse(ring.begin(), ring.end());
  ring.push_back(ring.front());
  return ring;
}

/// Where a local point is written: itself (local layers) or its [lon, lat] (RFC 7946).
using Position = std::function<Vec2(const Vec2&)>;

json coordinates(const Vec2& p) { return json::array({p.x, p.y}); }

json coordinates(const std::vector<Vec2>& points, const Position& position) {
  json out = json::array();
  for (const Vec2& p : points) out.push_back(coordinates(position(p)));
  return out;
}

/// A stored (closed, oriented) ring in the output coordinates, re-oriented there: a
/// projection keeps the winding of any non-degenerate ring, but checking costs nothing.
json ring_coordinates(const std::vector<Vec2>& ring, bool counter_clockwise, const Position& position) {
  std::vector<Vec2> mapped;
  mapped.reserve(ring.size());
  for (const Vec2& p : ring) mapped.push_back(position(p));
  return coordinates(closed_ring(std::move(mapped), counter_clockwise), [](const Vec2& p) { return p; });
}

json to_json(const PropertyValue& value) {
  return std::visit(
      [](const auto& v) -> json {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, double>) {
          if (!std::isfinite(v)) return nullptr;
        }
        return v;
      },
      value.value());
}

}  // namespace

void FeatureCollection::add_polygon_set(const PlainPolygonSet& set, Properties properties) {
  Feature feature{Kind::MultiPolygon, {}, {}, std::move(properties)};
  for (const PlainPolygon& polygon : set) {
    std::vector<std::vector<Vec2>> rings;
    rings.push_back(closed_ring(polygon.outer, /*counter_clockwise=*/true));
    for (const std::vector<Vec2>& hole : polygon.holes)
      rings.push_back(closed_ring(hole, /*counter_clockwise=*/false));
    feature.polygons.push_back(std::move(rings));
  }
  features_.push_back(std::move(feature));
}

void FeatureCollection::add_point(const Vec2& point, Properties properties) {
  check_finite(point, "point");
  features_.push_back(Feature{Kind::Point, {}, {point}, std::move(properties)});
}

void FeatureCollection::add_line(const std::vector<Vec2>& points, Properties properties) {
  if (points.size() < 2)
    throw Error("GeoJSON line: " + std::to_string(points.size()) +
                " points given, a LineString needs at least 2; this is a bug in the caller");
  for (const Vec2& p : points) check_finite(p, "line");
  features_.push_back(Feature{Kind::LineString, {}, points, std::move(properties)});
}

namespace {

/// The top-level members, one per line, before "features".
std::string header_text(const json& header) {
  // One feature per line: readable and diff-friendly, yet compact for big polygon layers.
  // nlohmann prints doubles in the shortest form that reads back to the same double.
  std::string text = "{\n";
  for (const auto& member : header.items())
    text += json(member.key()).dump() + ": " + member.value().dump() + ",\n";
  return text;
}

/// Longitude span of one geometry's positions, to refuse what RFC 7946 wants cut (§3.1.9).
void check_no_antimeridian(const std::vector<Vec2>& positions, const std::string& what) {
  if (positions.empty()) return;
  const auto [lo, hi] = std::minmax_element(positions.begin(), positions.end(),
                                            [](const Vec2& a, const Vec2& b) { return a.x < b.x; });
  if (hi->x - lo->x > 180)
    throw Error("GeoJSON " + what +
                ": a geometry crosses the antimeridian (longitude ±180) or surrounds a pole, "
                "which RFC 7946 geometries must be cut at; use the .local.geojson layer instead");
}

}  // namespace

std::string FeatureCollection::serialise(const std::string& header,
                                         const std::function<Vec2(const Vec2&)>& position,
                                         bool geographic) const {
  std::string text = header + "\"features\": [";
  for (std::size_t i = 0; i < features_.size(); ++i) {
    const Feature& f = features_[i];
    json feature;
    feature["type"] = "Feature";
    json properties = json::object();
    for (const auto& [key, value] : f.properties) properties[key] = to_json(value);
    feature["properties"] = std::move(properties);
    json geometry;
    std::vector<Vec2> all;  // the written positions, for the antimeridian check
    switch (f.kind) {
      case Kind::MultiPolygon: {
        geometry["type"] = "MultiPolygon";
        json polygons = json::array();
        for (const auto& rings : f.polygons) {
          json polygon = json::array();
          for (std::size_t r = 0; r < rings.size(); ++r) {
            // Stored rings are exterior first (counter-clockwise), then holes (clockwise).
            polygon.push_back(ring_coordinates(rings[r], r == 0, position));
            if (geographic)
              for (const auto& p : polygon.back()) all.push_back({p[0].get<double>(), p[1].get<double>()});
          }
          polygons.push_back(std::move(polygon));
        }
        geometry["coordinates"] = std::move(polygons);
        break;
      }
      case Kind::Point:
        geometry["type"] = "Point";
        geometry["coordinates"] = coordinates(position(f.points.front()));
        break;
      case Kind::LineString:
        geometry["type"] = "LineString";
        geometry["coordinates"] = coordinates(f.points, position);
        if (geographic)
          for (const auto& p : geometry["coordinates"])
            all.push_back({p[0].get<double>(), p[1].get<double>()});
        break;
    }
    if (geographic)
      check_no_antimeridian(all, "feature " + std::to_string(i) + (name_.empty() ? "" : " of " + name_));
    feature["geometry"] = std::move(geometry);
    text += (i == 0 ? "\n" : ",\n") + feature.dump();
  }
  text += features_.empty() ? "]\n}\n" : "\n]\n}\n";
  return text;
}

std::string FeatureCollection::to_string() const {
  json header;
  header["type"] = "FeatureCollection";
  if (!name_.empty()) header["name"] = name_;
  header["revisit:frame"] = "local-enu-metres";
  if (origin_) header["revisit:origin"] = {{"lat", origin_->lat_deg}, {"lon", origin_->lon_deg}};
  if (sensor_)
    header["revisit:sensor"] = {{"range_min_m", sensor_->range_min_m},
                                {"range_max_m", sensor_->range_max_m},
                                {"half_aperture_deg", sensor_->half_aperture_deg}};
  return serialise(
      header_text(header), [](const Vec2& p) { return p; }, /*geographic=*/false);
}

std::string FeatureCollection::to_rfc7946(const GeoOrigin& origin) const {
  const geodesy::LocalFrame frame(origin);
  json header;
  header["type"] = "FeatureCollection";
  // "name" is a foreign member RFC 7946 allows (§6.1); GDAL and QGIS show it as the layer name.
  if (!name_.empty()) header["name"] = name_;
  return serialise(
      header_text(header),
      [&frame](const Vec2& p) {
        const geodesy::LonLat g = frame.to_wgs84(p);
        return Vec2{g.lon_deg, g.lat_deg};
      },
      /*geographic=*/true);
}

LayerTexts layer_texts(const FeatureCollection& layers, const std::optional<GeoOrigin>& origin) {
  LayerTexts t;
  t.local = layers.to_string();
  // The WGS-84 copy is a convenience: where it cannot be drawn (a geometry across the
  // antimeridian or around a pole, e.g. an origin at a pole or on longitude ±180) it is
  // skipped with a warning, never the run's failure — validate accepted the map.
  if (!origin) return t;
  try {
    t.wgs84 = layers.to_rfc7946(*origin);
  } catch (const Error& e) {
    t.wgs84_refused = e.what();
  }
  return t;
}

std::vector<std::string> write_layers(files::OutputDir& out, const std::string& stem,
                                      const FeatureCollection& layers,
                                      const std::optional<GeoOrigin>& origin) {
  // Both texts before writing either, so a refused WGS-84 layer leaves no pending file.
  const LayerTexts t = layer_texts(layers, origin);
  std::vector<std::string> names{stem + ".local.geojson"};
  if (!t.wgs84_refused.empty())
    std::cerr << "revisit: warning: " << (out.path() / (stem + ".geojson")).string()
              << " not written: " << t.wgs84_refused << " (the local layer " << names[0]
              << " has every feature)\n";
  out.write(names[0], t.local);
  if (t.wgs84) {
    names.push_back(stem + ".geojson");
    out.write(names[1], *t.wgs84);
  }
  return names;
}

}  // namespace revisit::io::layers
