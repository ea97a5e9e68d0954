// A small RFC 7946 structural validator for the tests (no dependency on revisit): it lists
// what is wrong with a GeoJSON text, so that a test can show the problems, and be shown to
// fail on files that break the rules.
#pragma once

#include <nlohmann/json.hpp>

#include <cmath>
#include <string>
#include <vector>

namespace rfc7946 {

using nlohmann::json;

namespace detail {

inline bool is_position(const json& p) {
  return p.is_array() && (p.size() == 2 || p.size() == 3) && p[0].is_number() && p[1].is_number() &&
         (p.size() == 2 || p[2].is_number());
}

/// Twice the signed area of a closed ring in [lon, lat], relative to its first position.
inline double twice_area(const json& ring) {
  double sum = 0;
  const double ox = ring[0][0].get<double>(), oy = ring[0][1].get<double>();
  for (std::size_t i = 0; i + 1 < ring.size(); ++i) {
    const double ax = ring[i][0].get<double>() - ox, ay = ring[i][1].get<double>() - oy;
    const double bx = ring[i + 1][0].get<double>() - ox, by = ring[i + 1][1].get<double>() - oy;
    sum += ax * by - bx * ay;
  }
  return sum;
}

struct Checker {
  std::vector<std::string> problems;

  void problem(const std::string& where, const std::string& what) { problems.push_back(where + ": " + what); }

  /// Members RFC 7946 §7.1 says must not appear on objects of another type, plus "crs" (removed
  /// by §4) and revisit's local-frame members (they would lie about the coordinates).
  void forbidden_members(const json& o, const std::string& where, const std::vector<std::string>& names) {
    for (const std::string& n : names)
      if (o.contains(n)) problem(where, "member \"" + n + "\" is not allowed here");
    for (const char* n : {"crs", "revisit:frame", "revisit:origin"})
      if (o.contains(n)) problem(where, std::string("member \"") + n + "\" is not allowed in RFC 7946");
  }

  bool position(const json& p, const std::string& where) {
    if (!is_position(p)) {
      problem(where, "not a position [lon, lat]");
      return false;
    }
    const double lon = p[0].get<double>(), lat = p[1].get<double>();
    if (!(lon >= -180 && lon <= 180))
      problem(where, "longitude " + std::to_string(lon) + " outside [-180, 180]");
    if (!(lat >= -90 && lat <= 90)) problem(where, "latitude " + std::to_string(lat) + " outside [-90, 90]");
    return true;
  }

  bool positions(const json& a, const std::string& where, std::size_t min_count) {
    if (!a.is_array()) {
      problem(where, "not an array of positions");
      return false;
    }
    if (a.size() < min_count) problem(where, "fewer than " + std::to_string(min_count) + " positions");
    bool ok = a.size() >= min_count;
    for (std::size_t i = 0; i < a.size(); ++i)
      ok = position(a[i], where + "[" + std::to_string(i) + "]") && ok;
    return ok;
  }

  void polygon(const json& rings, const std::string& where) {
    if (!rings.is_array() || rings.empty()) {
      problem(where, "a Polygon needs an array of at least one linear ring");
      return;
    }
    for (std::size_t r = 0; r < rings.size(); ++r) {
      const std::string w = where + "[" + std::to_string(r) + "]";
      if (!positions(rings[r], w, 4)) continue;  // §3.1.6: four or more positions
      if (rings[r].front() != rings[r].back()) {
        problem(w, "ring not closed (first and last positions differ)");
        continue;
      }
      const double a = twice_area(rings[r]);
      if (r == 0 && !(a > 0)) problem(w, "exterior ring is not counter-clockwise");
      if (r > 0 && !(a < 0)) problem(w, "hole is not clockwise");
    }
  }

  void geometry(const json& g, const std::string& where) {
    if (g.is_null()) return;  // an unlocated feature is allowed
    if (!g.is_object() || !g.contains("type") || !g["type"].is_string()) {
      problem(where, "geometry must be an object with a type");
      return;
    }
    forbidden_members(g, where, {"geometry", "properties", "features"});
    const std::string type = g["type"];
    if (type == "GeometryCollection") {
      if (g.contains("coordinates")) problem(where, "a GeometryCollection has no coordinates");
      if (!g.contains("geometries") || !g["geometries"].is_array()) {
        problem(where, "a GeometryCollection needs geometries");
        return;
      }
      for (std::size_t i = 0; i < g["geometries"].size(); ++i)
        geometry(g["geometries"][i], where + ".geometries[" + std::to_string(i) + "]");
      return;
    }
    if (g.contains("geometries")) problem(where, "member \"geometries\" is only for GeometryCollection");
    if (!g.contains("coordinates")) {
      problem(where, "no coordinates");
      return;
    }
    const json& c = g["coordinates"];
    const std::string w = where + ".coordinates";
    if (type == "Point") {
      position(c, w);
    } else if (type == "MultiPoint") {
      positions(c, w, 0);
    } else if (type == "LineString") {
      positions(c, w, 2);
    } else if (type == "MultiLineString" || type == "Polygon" || type == "MultiPolygon") {
      if (!c.is_array()) {
        problem(w, "not an array");
        return;
      }
      for (std::size_t i = 0; i < c.size(); ++i) {
        const std::string wi = w + "[" + std::to_string(i) + "]";
        if (type == "MultiLineString")
          positions(c[i], wi, 2);
        else if (type == "MultiPolygon")
          polygon(c[i], wi);
      }
      if (type == "Polygon") polygon(c, w);
    } else {
      problem(where, "unknown geometry type \"" + type + "\"");
    }
  }
};

}  // namespace detail

/// Everything that keeps `text` from being an RFC 7946 FeatureCollection (empty if none).
inline std::vector<std::string> problems(const std::string& text) {
  detail::Checker c;
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {
    return {std::string("not JSON: ") + e.what()};
  }
  if (!doc.is_object() || doc.value("type", "") != "FeatureCollection") return {"not a FeatureCollection"};
  c.forbidden_members(doc, "(root)", {"coordinates", "geometries", "geometry", "properties"});
  if (!doc.contains("features") || !doc["features"].is_array()) return {"no features array"};
  for (std::size_t i = 0; i < doc["features"].size(); ++i) {
    const json& f = doc["features"][i];
    const std::string where = "features[" + std::to_string(i) + "]";
    if (!f.is_object() || f.value("type", "") != "Feature") {
      c.problem(where, "not a Feature");
      continue;
    }
    c.forbidden_members(f, where, {"coordinates", "geometries", "features"});
    if (!f.contains("geometry"))
      c.problem(where, "no geometry member");
    else
      c.geometry(f["geometry"], where + ".geometry");
    if (!f.contains("properties") || !(f["properties"].is_object() || f["properties"].is_null()))
      c.problem(where, "properties must be an object or null");
  }
  return c.problems;
}

}  // namespace rfc7946
