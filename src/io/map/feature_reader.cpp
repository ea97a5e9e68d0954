#include "feature_reader.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "exact_predicates.h"
#include "map_json.h"
#include "revisit/core/error.h"
#include "revisit/geometry/polygon_ops.h"
#include "revisit/io/files/user_file.h"

namespace revisit::io::map::detail {
namespace {

/// Coordinates and lengths beyond this are refused: a local frame spans a mission area, and
/// huge values only make the exact arithmetic slow (10,000 km is already absurd).
constexpr double kMaxCoordinateM = 1e7;
/// Most vertices of one polygon: the exact work grows with them.
constexpr std::size_t kMaxPolygonVertices = 1000;
/// A positive length below this (1 µm) is refused: see check_not_tiny.
constexpr double kMinLengthM = 1e-6;

/// Farthest a WGS-84 position may lie from the origin: the local frame is a tangent plane,
/// whose distances are off by more than 0.01 % (cos(d/R)) beyond 100 km.
constexpr double kMaxLonLatDistanceM = 1e5;

}  // namespace

void FeatureReader::report(const std::string& path, const std::string& what, const std::string& fix) {
  problems_.push_back(source_ + ": " + path + ": " + what + "; " + fix);
}

void FeatureReader::fail(const std::string& path, const std::string& what, const std::string& fix) {
  report(path, what, fix);
  throw Abandon{};
}

void FeatureReader::check_keys(const json& object, const std::string& path,
                               const std::vector<std::string>& allowed) {
  for (const auto& item : object.items()) {
    const std::string& key = item.key();
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    std::string best;
    std::size_t best_distance = std::string::npos;
    for (const std::string& candidate : allowed) {
      const std::size_t d = edit_distance(key, candidate);
      if (d < best_distance) best_distance = d, best = candidate;
    }
    const std::string where = path.empty() ? "the top level" : path;
    const std::string allowed_list = "(keys allowed in " + where + ": " + join_keys(allowed) + ")";
    // Only suggest a key that looks like a typo of the given one.
    const bool close = best_distance <= std::max<std::size_t>(2, key.size() / 3);
    report(child(path, key), "unknown key " + quote_json(key),
           close ? "did you mean " + best + "? " + allowed_list : "remove it " + allowed_list);
    if (close) suggested_.insert(child(path, best));
  }
}

const json& FeatureReader::required(const json& object, const std::string& path, const std::string& key,
                                    const std::string& fix) {
  if (!object.contains(key)) {
    // A typo of this key was already reported with the suggestion: one problem, one line.
    if (suggested_.count(child(path, key)) != 0) throw Abandon{};
    fail(child(path, key), "is missing", fix);
  }
  return object.at(key);
}

void FeatureReader::require_object(const json& j, const std::string& path, const std::string& example) {
  if (!j.is_object()) fail(path, "must be an object {…} (got " + describe(j) + ")", "write it as " + example);
}

double FeatureReader::number(const json& j, const std::string& path, const std::string& unit) {
  if (!j.is_number()) {
    std::string fix = "give a number in " + unit;
    if (j.is_string()) {
      const std::string s = j.get<std::string>();
      char* end = nullptr;
      std::strtod(s.c_str(), &end);
      if (!s.empty() && end != nullptr && *end == '\0') fix = "write it without quotes: " + s;
    }
    fail(path, "must be a number (got " + describe(j) + ")", fix);
  }
  const double v = j.get<double>();
  if (!std::isfinite(v)) fail(path, "is not a finite number", "give a finite number in " + unit);
  return v;
}

double FeatureReader::field(const json& object, const std::string& path, const std::string& key,
                            const std::string& unit, const std::string& fix_if_missing) {
  return number(required(object, path, key, fix_if_missing), child(path, key), unit);
}

void FeatureReader::check_not_tiny(double v, const std::string& path) {
  if (v > 0 && v < kMinLengthM)
    fail(path, "is " + format_number(v) + " m: more than 0 but less than 1e-6 m (a micrometre)",
         "write 0, or a length of at least 1e-6 m (arcs of a smaller radius cannot be certified)");
}

void FeatureReader::check_length(double v, const std::string& path) {
  if (v > kMaxCoordinateM)
    fail(path, "is " + format_number(v) + " m, more than the 1e7 m limit",
         "use metres of a local frame (a mission area, not a planet)");
}

void FeatureReader::check_non_negative(double v, const std::string& path, const std::string& fix) {
  if (v < 0) fail(path, "must be ≥ 0 (got " + format_number(v) + ")", fix);
  check_not_tiny(v, path);
  check_length(v, path);
}

Vec2 FeatureReader::point(const json& j, const std::string& path) {
  if (!j.is_array() || j.size() != 2)
    fail(path, "must be a point [x, y] in metres (got " + describe(j) + ")",
         "write it as [x, y], e.g. [12.5, -3]");
  Vec2 p;
  const bool ok = guard([&] { p.x = number(j[0], path + "[0]", "metres"); });
  if (!(guard([&] { p.y = number(j[1], path + "[1]", "metres"); }) && ok)) throw Abandon{};
  if (std::fabs(p.x) > kMaxCoordinateM || std::fabs(p.y) > kMaxCoordinateM)
    fail(path,
         "the point [" + format_number(p.x) + ", " + format_number(p.y) +
             "] is more than 1e7 m from the origin",
         "give local ENU metres around the origin, not projected or geodetic coordinates");
  if (origin_ == Origin::Valid && std::hypot(p.x, p.y) > geodesy::kMaxGeoDistanceM)
    fail(path,
         "the point [" + format_number(p.x) + ", " + format_number(p.y) +
             "] is more than 1000 km from the geodetic origin",
         "with an origin, local points must lie within 1000 km of it (the layers are "
         "geo-referenced through a tangent plane); check the coordinates or the origin");
  return p;
}

const geodesy::LocalFrame& FeatureReader::frame_for(const std::string& path) {
  if (origin_ == Origin::Absent)
    fail(path, "a WGS-84 position needs the map's origin to become local metres",
         "add \"origin\": {\"lat\": …, \"lon\": …} to the map, or give local metres "
         "(\"point\": [x, y], \"polygon\": [[x, y], …])");
  if (origin_ == Origin::Invalid) throw Abandon{};
  return *frame_;
}

Vec2 FeatureReader::lonlat_point(const json& j, const std::string& path) {
  const geodesy::LocalFrame& frame = frame_for(path);
  if (!j.is_array() || j.size() != 2)
    fail(path, "must be a WGS-84 position [lon, lat] in degrees (got " + describe(j) + ")",
         "write it as [lon, lat], longitude first as in GeoJSON, e.g. [-81.8, 24.55]");
  geodesy::LonLat g;
  const bool ok = guard([&] {
    g.lon_deg = number(j[0], path + "[0]", "degrees of longitude");
    if (g.lon_deg < -180 || g.lon_deg > 180)
      fail(path + "[0]", "a longitude must be in [-180, 180] degrees (got " + format_number(g.lon_deg) + ")",
           "write [lon, lat], longitude first, in degrees East");
  });
  const bool lat_ok = guard([&] {
    g.lat_deg = number(j[1], path + "[1]", "degrees of latitude");
    if (g.lat_deg < -90 || g.lat_deg > 90)
      fail(path + "[1]", "a latitude must be in [-90, 90] degrees (got " + format_number(g.lat_deg) + ")",
           "write [lon, lat]: longitude first, then latitude");
  });
  if (!(ok && lat_ok)) throw Abandon{};
  const auto distance_m = [&frame](const geodesy::LonLat& q) -> std::optional<double> {
    try {
      const Vec2 p = frame.to_local(q);
      return std::hypot(p.x, p.y);
    } catch (const Error&) {
      return std::nullopt;  // farther than a local frame converts
    }
  };
  const std::optional<double> d = distance_m(g);
  if (d && *d <= kMaxLonLatDistanceM) return frame.to_local(g);
  const geodesy::LonLat swapped{g.lat_deg, g.lon_deg};
  const bool swap_helps = std::fabs(g.lat_deg) <= 180 && std::fabs(g.lon_deg) <= 90 && [&] {
    const std::optional<double> ds = distance_m(swapped);
    return ds && *ds <= kMaxLonLatDistanceM;
  }();
  fail(path,
       "[" + format_number(g.lon_deg) + ", " + format_number(g.lat_deg) + "] is " +
           (d ? format_number(std::round(*d / 100) / 10) + " km" : "more than 1000 km") +
           " from the origin, more than the 100 km a local frame covers",
       swap_helps ? "did you swap them? write [lon, lat], longitude first (as in GeoJSON)"
                  : "check the position and the map's origin (the local frame is flat, its "
                    "distances are off by more than 0.01 % beyond 100 km)");
}

std::vector<Vec2> FeatureReader::polygon(const json& j, const std::string& path, bool geodetic) {
  if (geodetic) frame_for(path);
  const std::string example =
      geodetic ? "[[lon1, lat1], [lon2, lat2], [lon3, lat3], …]" : "[[x1, y1], [x2, y2], [x3, y3], …]";
  if (!j.is_array())
    fail(path, "must be an array of vertices (got " + describe(j) + ")", "write it as " + example);
  if (!j.empty() && j[0].is_number())
    fail(path, "must be an array of vertices (got a flat list of numbers)",
         std::string("wrap each vertex in brackets; for a single point use \"") +
             (geodetic ? "lonlat" : "point") + "\"");
  if (j.size() > kMaxPolygonVertices)
    fail(path,
         "has " + std::to_string(j.size()) + " vertices, more than the " +
             std::to_string(kMaxPolygonVertices) + " allowed",
         "simplify the polygon (e.g. Douglas-Peucker at the chart's accuracy): every vertex multiplies the "
         "exact work of every leg that sees it");
  std::vector<Vec2> vertices;
  bool ok = true;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string vertex = path + "[" + std::to_string(i) + "]";
    ok =
        guard([&] { vertices.push_back(geodetic ? lonlat_point(j[i], vertex) : point(j[i], vertex)); }) && ok;
  }
  if (!ok) throw Abandon{};
  if (all_collinear(vertices))  // geometry would call it self-intersecting: say it plainly
    fail(path, "the polygon has zero area (all its vertices lie on one line)",
         "give at least 3 vertices that are not on one line");
  if (const std::optional<std::string> problem = geometry::polygon_problem(vertices))
    fail(path, *problem,
         "give a simple polygon with at least 3 distinct vertices, without repeating the first "
         "vertex at the end");
  // Orientation from the exact shoelace sum: never wrong on thin polygons, unlike a double sum.
  if (is_clockwise(vertices)) std::reverse(vertices.begin(), vertices.end());
  return vertices;
}

std::vector<Vec2> FeatureReader::shape(const json& j, const std::string& path) {
  std::vector<std::string> given;
  for (const char* key : {"point", "polygon", "lonlat", "lonlat_polygon"})
    if (j.contains(key)) given.emplace_back(key);
  if (given.size() > 1) fail(path, "has both " + given[0] + " and " + given[1], "keep exactly one of them");
  if (given.empty()) {
    for (const char* key : {"point", "polygon", "lonlat", "lonlat_polygon"})
      if (suggested_.count(child(path, key)) != 0) throw Abandon{};  // its typo is reported
    fail(path, "has neither point nor polygon",
         "add \"point\": [x, y] or \"polygon\": [[x, y], …] in local metres (or, with an "
         "origin, \"lonlat\": [lon, lat] or \"lonlat_polygon\": [[lon, lat], …])");
  }
  const std::string& key = given.front();
  const std::string key_path = child(path, key);
  if (key == "point") return {point(j.at(key), key_path)};
  if (key == "lonlat") return {lonlat_point(j.at(key), key_path)};
  return polygon(j.at(key), key_path, key == "lonlat_polygon");
}

std::string FeatureReader::element_path(const json& j, const std::string& base) {
  if (j.is_object() && j.contains("id") && j.at("id").is_string())
    return base + " (id " + quote_json(j.at("id").get<std::string>()) + ")";
  return base;
}

std::string FeatureReader::read_id(const json& j, const std::string& path) {
  const json& id = required(j, path, "id", "add \"id\": \"a unique name\"");
  if (!id.is_string())
    fail(child(path, "id"), "must be a string (got " + describe(id) + ")",
         "write the id in quotes, e.g. \"id\": \"L1\"");
  const std::string value = id.get<std::string>();
  if (value.empty()) fail(child(path, "id"), "is empty", "give it a unique name, e.g. \"L1\"");
  for (const char c : value)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F)
      fail(child(path, "id"),
           "the id " + quote_json(value) + " holds a control character (NUL, newline, tab …)",
           "remove it: ids name layers, the plan's legs table and the SVG labels");
  if (value.size() > files::kMaxIdBytes)
    fail(child(path, "id"),
         "the id " + quote_json(value) + " is longer than " + std::to_string(files::kMaxIdBytes) + " bytes",
         "give it a shorter name");
  // Landmarks, the target and obstacles share one id space: plans and layers name them.
  const auto [it, inserted] = ids_.emplace(value, path);
  if (!inserted)
    fail(child(path, "id"), "duplicate id " + quote_json(value) + " (already used by " + it->second + ")",
         "give every landmark, every target and every obstacle its own id");
  return value;
}

}  // namespace revisit::io::map::detail
