#include "revisit/io/map_reader.h"

#include <gmpxx.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <utility>
#include <vector>

#include "revisit/core/error.h"
#include "revisit/geometry/polygon_ops.h"

namespace revisit::io {
namespace {

using nlohmann::json;

/// Coordinates and lengths beyond this are refused: a local frame spans a mission area, and
/// huge values only make the exact arithmetic slow (10,000 km is already absurd).
constexpr double kMaxCoordinateM = 1e7;

/// Shortest decimal form that reads back as the same double (so messages never show
/// "15 ≥ 15" for a value a hair below 15), without exponent for ordinary values.
std::string format_number(double v) {
  std::string s = json(v).dump();  // nlohmann prints the shortest round-trip form
  if (s.size() > 2 && s.compare(s.size() - 2, 2, ".0") == 0) s.resize(s.size() - 2);
  return s;
}

std::string quote_json(const std::string& s) { return json(s).dump(); }

std::string join_keys(const std::vector<std::string>& keys) {
  std::string out;
  for (const std::string& k : keys) out += (out.empty() ? "" : ", ") + k;
  return out;
}

std::string shortened(const std::string& s) {
  return s.size() > 40 ? s.substr(0, 37) + "..." : s;
}

/// What a JSON value is, for "got …" in messages.
std::string describe(const json& j) {
  switch (j.type()) {
    case json::value_t::null: return "null";
    case json::value_t::boolean: return j.get<bool>() ? "true" : "false";
    case json::value_t::string: return "the string " + quote_json(shortened(j.get<std::string>()));
    case json::value_t::array:
      return "an array of " + std::to_string(j.size()) + (j.size() == 1 ? " element" : " elements");
    case json::value_t::object: return "an object";
    case json::value_t::number_float: return "the number " + format_number(j.get<double>());
    case json::value_t::number_integer:
    case json::value_t::number_unsigned: return "the number " + j.dump();
    default: return "a value of type " + std::string(j.type_name());
  }
}

/// Edit distance, to suggest the known key closest to a typo.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t substitution = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
      diagonal = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, substitution});
    }
  }
  return row[b.size()];
}

/// True if at least 3 vertices are given and all lie on one line (checked exactly).
bool all_collinear(const std::vector<Vec2>& v) {
  if (v.size() < 3) return false;
  // The direction comes from the first vertex distinct from v[0] (repeats say nothing).
  std::size_t d = 1;
  while (d < v.size() && v[d].x == v[0].x && v[d].y == v[0].y) ++d;
  for (std::size_t i = d + 1; i < v.size(); ++i) {
    const mpq_class cross = (mpq_class(v[d].x) - v[0].x) * (mpq_class(v[i].y) - v[0].y) -
                            (mpq_class(v[d].y) - v[0].y) * (mpq_class(v[i].x) - v[0].x);
    if (cross != 0) return false;
  }
  return true;
}

std::string child(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

// ---- JSON text → DOM ---------------------------------------------------------------------
// nlohmann's DOM parser loses the position of a number overflow (1e999) and silently keeps
// the last of two equal keys; this SAX builder keeps both and knows the feature path being
// parsed, so even syntax errors say where they are in map terms.

class DomBuilder {
 public:
  DomBuilder(const std::string& text, const std::string& source) : text_(text), source_(source) {}

  bool null() { return put(json(nullptr)); }
  bool boolean(bool v) { return put(json(v)); }
  bool number_integer(json::number_integer_t v) { return put(json(v)); }
  bool number_unsigned(json::number_unsigned_t v) { return put(json(v)); }
  bool number_float(json::number_float_t v, const std::string& /*text*/) { return put(json(v)); }
  bool string(std::string& v) { return put(json(std::move(v))); }
  bool binary(json::binary_t& v) { return put(json::binary(std::move(v))); }
  bool start_object(std::size_t /*elements*/) { return open(json::object()); }
  bool start_array(std::size_t /*elements*/) { return open(json::array()); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }

  bool key(std::string& k) {
    Frame& frame = frames_.back();
    if (frame.container->contains(k)) {
      frame.key = k;  // so that path() ends with this key
      failure_ = source_ + ": " + path() + ": the key " + quote_json(k) +
                 " appears twice in the same object; keep only one (JSON readers would "
                 "silently drop one of them)";
      return false;
    }
    frame.key = k;
    (*frame.container)[k] = nullptr;
    return true;
  }

  bool parse_error(std::size_t position, const std::string& last_token, const json::exception& ex) {
    const std::size_t end = std::min(position, text_.size());
    const std::size_t line = 1 + static_cast<std::size_t>(
                                     std::count(text_.begin(), text_.begin() + end, '\n'));
    const std::size_t line_start = text_.rfind('\n', end == 0 ? 0 : end - 1);
    // 1-based column of the last character read (nlohmann's convention), at least 1.
    const std::size_t column =
        std::max<std::size_t>(1, line_start == std::string::npos ? end : end - line_start - 1);
    const std::string line_column =
        "line " + std::to_string(line) + ", column " + std::to_string(column);
    if (ex.id == 406) {  // number overflow: JSON has no NaN/inf literal, so they arrive as 1e999
      // Reported before the number is stored: name the element it would have been.
      const std::string feature = path(/*pending_element=*/true);
      const std::string where = feature.empty() ? line_column : feature + " (" + line_column + ")";
      failure_ = source_ + ": " + where + ": the number " + last_token +
                 " is not finite (it overflows a double: JSON has no NaN or infinity); write a "
                 "finite number";
      return false;
    }
    // nlohmann says "[json.exception.parse_error.101] parse error at line L, column C: what".
    std::string detail = ex.what();
    const std::size_t bracket = detail.find("] ");
    if (bracket != std::string::npos) detail = detail.substr(bracket + 2);
    const std::size_t colon = detail.find(": ");
    if (detail.rfind("parse error", 0) == 0 && colon != std::string::npos)
      detail = detail.substr(colon + 2);
    // A syntax error sits between values: the last feature read is only a hint of where.
    const std::string feature = path();
    const std::string where = feature.empty() ? line_column : line_column + " (near " + feature + ")";
    failure_ = source_ + ": " + where + ": invalid JSON: " + detail +
               "; fix the JSON syntax there (a missing comma, quote or bracket is the usual "
               "cause)";
    return false;
  }

  json& root() { return root_; }
  const std::optional<std::string>& failure() const { return failure_; }

 private:
  struct Frame {
    json* container;     ///< stable: a parent never grows while a child is open
    std::string key;     ///< object: the key whose value comes next
    std::size_t count;   ///< array: elements started so far
  };

  json* slot() {
    if (frames_.empty()) return &root_;
    Frame& frame = frames_.back();
    if (frame.container->is_array()) {
      ++frame.count;
      frame.container->push_back(nullptr);
      return &frame.container->back();
    }
    return &(*frame.container)[frame.key];
  }
  bool put(json v) {
    *slot() = std::move(v);
    return true;
  }
  bool open(json v) {
    json* s = slot();
    *s = std::move(v);
    frames_.push_back(Frame{s, "", 0});
    return true;
  }
  bool close() {
    frames_.pop_back();
    return true;
  }

  /// The feature path being parsed, e.g. landmarks[3].polygon[2]: the last element started,
  /// or with `pending_element` the one about to start in the innermost array.
  std::string path(bool pending_element = false) const {
    std::string out;
    for (std::size_t i = 0; i < frames_.size(); ++i) {
      const Frame& frame = frames_[i];
      if (frame.container->is_array()) {
        const bool innermost = i + 1 == frames_.size();
        if (pending_element && innermost)
          out += "[" + std::to_string(frame.count) + "]";
        else if (frame.count > 0)
          out += "[" + std::to_string(frame.count - 1) + "]";
      } else if (!frame.key.empty()) {
        out = child(out, frame.key);
      }
    }
    return out;
  }

  const std::string& text_;
  const std::string& source_;
  json root_;
  std::vector<Frame> frames_;
  std::optional<std::string> failure_;
};

// ---- DOM → Map -----------------------------------------------------------------------------

class MapReader {
 public:
  explicit MapReader(std::string source) : source_(std::move(source)) {}

  Map read(const json& root) {
    Map map;
    map.source = source_;
    if (!root.is_object())
      fail("(top level)", "a map must be a JSON object {…} (got " + describe(root) + ")",
           "write the map as one object with name, sensor, motion, landmarks, target, start");
    check_keys(root, "",
               {"name", "origin", "sensor", "motion", "landmarks", "target", "start", "obstacles"});

    const json& name = required(root, "", "name", "add \"name\": \"my map\"");
    if (!name.is_string())
      fail("name", "must be a string (got " + describe(name) + ")", "write \"name\": \"my map\"");
    map.name = name.get<std::string>();
    if (map.name.empty()) fail("name", "is empty", "give the map a name");

    if (root.contains("origin")) map.origin = read_origin(root.at("origin"));
    map.sensor = read_sensor(required(
        root, "", "sensor",
        "add \"sensor\": {\"range_min_m\": 2, \"range_max_m\": 15, \"half_aperture_deg\": 20}"));
    map.motion = read_motion(required(root, "", "motion",
                                      "add \"motion\": {\"heading_error_deg\": 5, "
                                      "\"speed_mps\": 1, \"speed_error\": 0.1}"));

    const json& landmarks =
        required(root, "", "landmarks", "add \"landmarks\": [{\"id\": \"L1\", \"point\": [x, y]}]");
    if (!landmarks.is_array())
      fail("landmarks", "must be an array of landmarks (got " + describe(landmarks) + ")",
           "write \"landmarks\": [{\"id\": \"L1\", \"point\": [x, y]}, …]");
    if (landmarks.empty())
      fail("landmarks", "the list is empty",
           "add at least one landmark: the plan relocates the vehicle on landmarks");
    for (std::size_t i = 0; i < landmarks.size(); ++i)
      map.landmarks.push_back(read_landmark(landmarks[i], "landmarks", i));

    map.target = read_landmark(
        required(root, "", "target", "add \"target\": {\"id\": \"T\", \"point\": [x, y]}"),
        "target", std::nullopt);
    map.start = read_start(
        required(root, "", "start", "add \"start\": {\"point\": [x, y]}"));

    if (root.contains("obstacles")) {
      const json& obstacles = root.at("obstacles");
      if (!obstacles.is_array())
        fail("obstacles", "must be an array of obstacles (got " + describe(obstacles) + ")",
             "write \"obstacles\": [{\"id\": \"O1\", \"polygon\": [[x, y], …]}]");
      for (std::size_t i = 0; i < obstacles.size(); ++i)
        map.obstacles.push_back(read_obstacle(obstacles[i], i));
    }
    return map;
  }

 private:
  [[noreturn]] void fail(const std::string& path, const std::string& what,
                         const std::string& fix) const {
    throw Error(source_ + ": " + path + ": " + what + "; " + fix);
  }

  /// Refuses keys not in `allowed`, suggesting the closest allowed one.
  void check_keys(const json& object, const std::string& path,
                  const std::vector<std::string>& allowed) const {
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
      fail(child(path, key), "unknown key " + quote_json(key),
           close ? "did you mean " + best + "? " + allowed_list : "remove it " + allowed_list);
    }
  }

  const json& required(const json& object, const std::string& path, const std::string& key,
                       const std::string& fix) const {
    if (!object.contains(key)) fail(child(path, key), "is missing", fix);
    return object.at(key);
  }

  void require_object(const json& j, const std::string& path, const std::string& example) const {
    if (!j.is_object())
      fail(path, "must be an object {…} (got " + describe(j) + ")", "write it as " + example);
  }

  /// A finite JSON number (never a string holding one: types are part of the format).
  double number(const json& j, const std::string& path, const std::string& unit) const {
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

  double field(const json& object, const std::string& path, const std::string& key,
               const std::string& unit, const std::string& fix_if_missing) const {
    return number(required(object, path, key, fix_if_missing), child(path, key), unit);
  }

  void check_length(double v, const std::string& path) const {
    if (v > kMaxCoordinateM)
      fail(path, "is " + format_number(v) + " m, more than the 1e7 m limit",
           "use metres of a local frame (a mission area, not a planet)");
  }

  void check_non_negative(double v, const std::string& path, const std::string& fix) const {
    if (v < 0) fail(path, "must be ≥ 0 (got " + format_number(v) + ")", fix);
    check_length(v, path);
  }

  GeoOrigin read_origin(const json& j) const {
    require_object(j, "origin", "{\"lat\": 48.38, \"lon\": -4.49}");
    check_keys(j, "origin", {"lat", "lon"});
    GeoOrigin origin;
    origin.lat_deg = field(j, "origin", "lat", "degrees", "add \"lat\": latitude in degrees (WGS-84)");
    origin.lon_deg = field(j, "origin", "lon", "degrees", "add \"lon\": longitude in degrees (WGS-84)");
    if (origin.lat_deg < -90 || origin.lat_deg > 90)
      fail("origin.lat", "must be in [-90, 90] degrees (got " + format_number(origin.lat_deg) + ")",
           "check that lat and lon are not swapped");
    if (origin.lon_deg < -180 || origin.lon_deg > 180)
      fail("origin.lon",
           "must be in [-180, 180] degrees (got " + format_number(origin.lon_deg) + ")",
           "give the longitude in degrees East, between -180 and 180");
    return origin;
  }

  Sensor read_sensor(const json& j) const {
    require_object(j, "sensor", "{\"range_min_m\": 2, \"range_max_m\": 15, \"half_aperture_deg\": 20}");
    check_keys(j, "sensor", {"range_min_m", "range_max_m", "half_aperture_deg"});
    Sensor s;
    s.range_min_m = field(j, "sensor", "range_min_m", "metres",
                          "add \"range_min_m\": the blind range of the sonar in metres (0 if none)");
    s.range_max_m = field(j, "sensor", "range_max_m", "metres",
                          "add \"range_max_m\": the maximum detection range in metres");
    s.half_aperture_deg = field(j, "sensor", "half_aperture_deg", "degrees",
                                "add \"half_aperture_deg\": HALF the beam width in degrees");
    check_non_negative(s.range_min_m, "sensor.range_min_m",
                       "a range cannot be negative; use 0 for a sonar without a blind zone");
    check_length(s.range_max_m, "sensor.range_max_m");
    if (s.range_min_m >= s.range_max_m)
      fail("sensor.range_min_m",
           "must be < range_max_m (got " + format_number(s.range_min_m) + " ≥ " +
               format_number(s.range_max_m) + ")",
           "make range_min_m smaller than range_max_m");
    if (!(s.half_aperture_deg > 0 && s.half_aperture_deg <= 180))
      fail("sensor.half_aperture_deg",
           "must be in (0, 180] degrees (got " + format_number(s.half_aperture_deg) + ")",
           "it is HALF the beam width: a 40° sonar has half_aperture_deg 20, and 180 means "
           "all around (range-only)");
    return s;
  }

  Motion read_motion(const json& j) const {
    require_object(j, "motion", "{\"heading_error_deg\": 5, \"speed_mps\": 1, \"speed_error\": 0.1}");
    check_keys(j, "motion", {"heading_error_deg", "speed_mps", "speed_error", "max_leg_length_m"});
    Motion m;
    m.heading_error_deg = field(j, "motion", "heading_error_deg", "degrees",
                                "add \"heading_error_deg\": the compass error half width α");
    m.speed_mps = field(j, "motion", "speed_mps", "metres per second",
                        "add \"speed_mps\": the commanded speed in m/s");
    m.speed_error = field(j, "motion", "speed_error", "a fraction of speed_mps",
                          "add \"speed_error\": the relative speed error (0.1 for ±10 %)");
    if (!(m.heading_error_deg >= 0 && m.heading_error_deg < 90))
      fail("motion.heading_error_deg",
           "must be in [0, 90) degrees (got " + format_number(m.heading_error_deg) + ")",
           "it is the half width α of the compass error, δ ∈ [−α, α] (the paper uses 5)");
    if (!(m.speed_mps > 0))
      fail("motion.speed_mps", "must be > 0 (got " + format_number(m.speed_mps) + ")",
           "give the commanded speed in m/s (about 1 for a small AUV)");
    if (!(m.speed_error >= 0 && m.speed_error < 1))
      fail("motion.speed_error", "must be in [0, 1) (got " + format_number(m.speed_error) + ")",
           "it is a fraction of speed_mps: 0.1 means the speed is within ±10 %");
    if (j.contains("max_leg_length_m")) {
      const double length = number(j.at("max_leg_length_m"), "motion.max_leg_length_m", "metres");
      if (!(length > 0))
        fail("motion.max_leg_length_m", "must be > 0 (got " + format_number(length) + ")",
             "give the longest leg in metres, or remove the key for unbounded legs");
      check_length(length, "motion.max_leg_length_m");
      m.max_leg_length_m = length;
    }
    return m;
  }

  Vec2 point(const json& j, const std::string& path) const {
    if (!j.is_array() || j.size() != 2)
      fail(path, "must be a point [x, y] in metres (got " + describe(j) + ")",
           "write it as [x, y], e.g. [12.5, -3]");
    const Vec2 p{number(j[0], path + "[0]", "metres"), number(j[1], path + "[1]", "metres")};
    if (std::fabs(p.x) > kMaxCoordinateM || std::fabs(p.y) > kMaxCoordinateM)
      fail(path,
           "the point [" + format_number(p.x) + ", " + format_number(p.y) +
               "] is more than 1e7 m from the origin",
           "give local ENU metres around the origin, not projected or geodetic coordinates");
    return p;
  }

  /// A simple polygon, counter-clockwise (a clockwise one is reversed).
  std::vector<Vec2> polygon(const json& j, const std::string& path) const {
    if (!j.is_array())
      fail(path, "must be an array of vertices [[x, y], …] (got " + describe(j) + ")",
           "write it as [[x1, y1], [x2, y2], [x3, y3], …]");
    if (!j.empty() && j[0].is_number())
      fail(path, "must be an array of vertices [[x, y], …] (got a flat list of numbers)",
           "wrap each vertex in brackets; for a single point use \"point\": [x, y]");
    std::vector<Vec2> vertices;
    for (std::size_t i = 0; i < j.size(); ++i)
      vertices.push_back(point(j[i], path + "[" + std::to_string(i) + "]"));
    if (all_collinear(vertices))  // geometry would call it self-intersecting: say it plainly
      fail(path, "the polygon has zero area (all its vertices lie on one line)",
           "give at least 3 vertices that are not on one line");
    if (const std::optional<std::string> problem = geometry::polygon_problem(vertices))
      fail(path, *problem, "give a simple polygon with at least 3 distinct vertices, without "
                           "repeating the first vertex at the end");
    // Orientation from the exact shoelace sum (every double is a rational): never wrong on
    // thin polygons, unlike a double sum.
    mpq_class twice_area = 0;
    for (std::size_t i = 0; i < vertices.size(); ++i) {
      const Vec2& a = vertices[i];
      const Vec2& b = vertices[(i + 1) % vertices.size()];
      twice_area += mpq_class(a.x) * mpq_class(b.y) - mpq_class(b.x) * mpq_class(a.y);
    }
    if (sgn(twice_area) < 0) std::reverse(vertices.begin(), vertices.end());
    return vertices;
  }

  /// Exactly one of "point" and "polygon".
  std::vector<Vec2> shape(const json& j, const std::string& path) const {
    const bool has_point = j.contains("point");
    const bool has_polygon = j.contains("polygon");
    if (has_point && has_polygon)
      fail(path, "has both point and polygon", "keep exactly one of them");
    if (!has_point && !has_polygon)
      fail(path, "has neither point nor polygon",
           "add \"point\": [x, y] or \"polygon\": [[x, y], …]");
    if (has_point) return {point(j.at("point"), child(path, "point"))};
    return polygon(j.at("polygon"), child(path, "polygon"));
  }

  /// Path of an array element or the target, with its id when it has a readable one, e.g.
  /// landmarks[3] (id "L4"): users think in ids, JSON tools in indices.
  std::string element_path(const json& j, const std::string& base) const {
    if (j.is_object() && j.contains("id") && j.at("id").is_string())
      return base + " (id " + quote_json(j.at("id").get<std::string>()) + ")";
    return base;
  }

  std::string read_id(const json& j, const std::string& path) {
    const json& id = required(j, path, "id", "add \"id\": \"a unique name\"");
    if (!id.is_string())
      fail(child(path, "id"), "must be a string (got " + describe(id) + ")",
           "write the id in quotes, e.g. \"id\": \"L1\"");
    const std::string value = id.get<std::string>();
    if (value.empty()) fail(child(path, "id"), "is empty", "give it a unique name, e.g. \"L1\"");
    // Landmarks, the target and obstacles share one id space: plans and layers name them.
    const auto [it, inserted] = ids_.emplace(value, path);
    if (!inserted)
      fail(child(path, "id"), "duplicate id " + quote_json(value) + " (already used by " + it->second + ")",
           "give every landmark, the target and every obstacle its own id");
    return value;
  }

  Landmark read_landmark(const json& j, const std::string& list, std::optional<std::size_t> index) {
    const std::string base = index ? list + "[" + std::to_string(*index) + "]" : list;
    require_object(j, base, "{\"id\": \"L1\", \"point\": [x, y]}");
    const std::string path = element_path(j, base);
    check_keys(j, path, {"id", "point", "polygon", "position_error_m"});
    Landmark landmark;
    landmark.id = read_id(j, path);
    landmark.shape = shape(j, path);
    if (j.contains("position_error_m")) {
      landmark.position_error_m =
          number(j.at("position_error_m"), child(path, "position_error_m"), "metres");
      check_non_negative(landmark.position_error_m, child(path, "position_error_m"),
                         "it is the radius of the charted position's uncertainty (0 if exact)");
    }
    return landmark;
  }

  Start read_start(const json& j) const {
    require_object(j, "start", "{\"point\": [x, y], \"radius_m\": 2}");
    check_keys(j, "start", {"point", "radius_m", "polygon"});
    Start start;
    start.shape = shape(j, "start");
    if (j.contains("radius_m")) {
      if (!start.is_point())
        fail("start.radius_m", "only applies to a point start",
             "remove radius_m, or give a point with radius_m instead of the polygon");
      start.radius_m = number(j.at("radius_m"), "start.radius_m", "metres");
      check_non_negative(start.radius_m, "start.radius_m",
                         "it is the radius of the initial position uncertainty (0 if exact)");
    }
    return start;
  }

  Obstacle read_obstacle(const json& j, std::size_t index) {
    const std::string base = "obstacles[" + std::to_string(index) + "]";
    require_object(j, base, "{\"id\": \"O1\", \"polygon\": [[x, y], …]}");
    const std::string path = element_path(j, base);
    check_keys(j, path, {"id", "polygon"});
    Obstacle obstacle;
    obstacle.id = read_id(j, path);
    obstacle.polygon = polygon(required(j, path, "polygon", "add \"polygon\": [[x, y], …]"),
                               child(path, "polygon"));
    return obstacle;
  }

  std::string source_;
  std::map<std::string, std::string> ids_;  ///< id → feature path of its first use
};

}  // namespace

Map parse_map(const std::string& json_text, const std::string& source) {
  DomBuilder builder(json_text, source);
  const bool ok = json::sax_parse(json_text, &builder, json::input_format_t::json,
                                  /*strict=*/true, /*ignore_comments=*/false);
  if (!ok || builder.failure())
    throw Error(builder.failure().value_or(source + ": invalid JSON; check the file"));
  return MapReader(source).read(builder.root());
}

Map read_map(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw Error(path + ": is a folder, not a map file; give the path of a .json map");
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw Error(path + ": cannot open the map file (" + std::strerror(errno) +
                "); check the path and the permissions");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw Error(path + ": cannot read the map file; check the disk and permissions");
  return parse_map(text, path);
}

}  // namespace revisit::io
