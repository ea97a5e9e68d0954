#include "revisit/io/geojson.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "revisit/core/error.h"

namespace revisit::io {
namespace {

// ordered_json keeps the GeoJSON reading order (type first), friendlier to people.
using json = nlohmann::ordered_json;

void check_finite(const Vec2& p, const char* what) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y))
    throw Error(std::string("GeoJSON ") + what +
                ": a coordinate is not finite; this is a bug in the caller (only finite "
                "metres can be written)");
}

/// Twice the signed area in doubles: only used to choose the winding of a display copy.
double twice_signed_area(const std::vector<Vec2>& ring) {
  double sum = 0;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Vec2& a = ring[i];
    const Vec2& b = ring[(i + 1) % ring.size()];
    sum += (a.x - b.x) * (a.y + b.y);  // trapezoids: better conditioned than x·y products
  }
  return sum;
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

json coordinates(const Vec2& p) { return json::array({p.x, p.y}); }

json coordinates(const std::vector<Vec2>& points) {
  json out = json::array();
  for (const Vec2& p : points) out.push_back(coordinates(p));
  return out;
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

std::string FeatureCollection::to_string() const {
  json header;
  header["type"] = "FeatureCollection";
  if (!name_.empty()) header["name"] = name_;
  header["revisit:frame"] = "local-enu-metres";
  if (origin_) header["revisit:origin"] = {{"lat", origin_->lat_deg}, {"lon", origin_->lon_deg}};
  // One feature per line: readable and diff-friendly, yet compact for big polygon layers.
  // nlohmann prints doubles in the shortest form that reads back to the same double.
  std::string text = "{\n";
  for (const auto& member : header.items())
    text += json(member.key()).dump() + ": " + member.value().dump() + ",\n";
  text += "\"features\": [";
  for (std::size_t i = 0; i < features_.size(); ++i) {
    const Feature& f = features_[i];
    json feature;
    feature["type"] = "Feature";
    json properties = json::object();
    for (const auto& [key, value] : f.properties) properties[key] = to_json(value);
    feature["properties"] = std::move(properties);
    json geometry;
    switch (f.kind) {
      case Kind::MultiPolygon: {
        geometry["type"] = "MultiPolygon";
        json polygons = json::array();
        for (const auto& rings : f.polygons) {
          json polygon = json::array();
          for (const auto& ring : rings) polygon.push_back(coordinates(ring));
          polygons.push_back(std::move(polygon));
        }
        geometry["coordinates"] = std::move(polygons);
        break;
      }
      case Kind::Point:
        geometry["type"] = "Point";
        geometry["coordinates"] = coordinates(f.points.front());
        break;
      case Kind::LineString:
        geometry["type"] = "LineString";
        geometry["coordinates"] = coordinates(f.points);
        break;
    }
    feature["geometry"] = std::move(geometry);
    text += (i == 0 ? "\n" : ",\n") + feature.dump();
  }
  text += features_.empty() ? "]\n}\n" : "\n]\n}\n";
  return text;
}

}  // namespace revisit::io
