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
#include <set>
#include <sstream>
#include <utility>
#include <vector>

#include "revisit/core/error.h"
#include "revisit/geometry/polygon_ops.h"
#include "revisit/io/geo.h"
#include "revisit/io/user_file.h"

namespace revisit::io {
namespace {

using nlohmann::json;

/// Coordinates and lengths beyond this are refused: a local frame spans a mission area, and
/// huge values only make the exact arithmetic slow (10,000 km is already absurd).
constexpr double kMaxCoordinateM = 1e7;
/// Most vertices of one polygon, and most landmarks of a map: the exact work grows with both.
constexpr std::size_t kMaxPolygonVertices = 1000;
constexpr std::size_t kMaxLandmarks = 5000;
/// A positive length below this (1 µm) is refused: see check_not_tiny.
constexpr double kMinLengthM = 1e-6;
/// Slowest commanded speed (m/s): leg durations (distance / speed) must stay finite numbers.
constexpr double kMinSpeedMps = 1e-3;

/// Shortest decimal form that reads back as the same double (so messages never show
/// "15 ≥ 15" for a value a hair below 15), without exponent for ordinary values.
std::string format_number(double v) {
  std::string s = json(v).dump();  // nlohmann prints the shortest round-trip form
  if (s.size() > 2 && s.compare(s.size() - 2, 2, ".0") == 0) s.resize(s.size() - 2);
  return s;
}

/// A user string for a message: quoted, control characters escaped, at most 60 characters
/// (a 1 MB id is never copied whole; a cut never splits a UTF-8 character).
std::string quote_json(const std::string& s) { return "\"" + printable(s, 60) + "\""; }

std::string join_keys(const std::vector<std::string>& keys) {
  std::string out;
  for (const std::string& k : keys) out += (out.empty() ? "" : ", ") + k;
  return out;
}

/// What a JSON value is, for "got …" in messages.
std::string describe(const json& j) {
  switch (j.type()) {
    case json::value_t::null:
      return "null";
    case json::value_t::boolean:
      return j.get<bool>() ? "true" : "false";
    case json::value_t::string:
      return "the string \"" + printable(j.get<std::string>(), 37) + "\"";
    case json::value_t::array:
      return "an array of " + std::to_string(j.size()) + (j.size() == 1 ? " element" : " elements");
    case json::value_t::object:
      return "an object";
    case json::value_t::number_float:
      return "the number " + format_number(j.get<double>());
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
      return "the number " + j.dump();
    default:
      return "a value of type " + std::string(j.type_name());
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

/// The feature path of `key` in `path`; a user's key is escaped (a newline or a NUL in a key
/// must not break the one-line message) and shortened.
std::string child(const std::string& path, const std::string& key) {
  const std::string k = printable(key, 60);
  return path.empty() ? k : path + "." + k;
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
    frame.key = k;  // so that path() ends with this key
    if (frame.container->contains(k))
      // Not fatal: the document is still well formed, so the rest is read and checked too
      // (the last value is kept, and checked like any other).
      duplicates_.push_back(source_ + ": " + path() + ": the key " + quote_json(k) +
                            " appears twice in the same object; keep only one (JSON readers "
                            "would silently drop one of them)");
    (*frame.container)[k] = nullptr;
    return true;
  }

  bool parse_error(std::size_t position, const std::string& last_token, const json::exception& ex) {
    const std::size_t end = std::min(position, text_.size());
    const std::size_t line =
        1 + static_cast<std::size_t>(std::count(text_.begin(), text_.begin() + end, '\n'));
    const std::size_t line_start = text_.rfind('\n', end == 0 ? 0 : end - 1);
    // 1-based column of the last character read (nlohmann's convention), at least 1.
    const std::size_t column =
        std::max<std::size_t>(1, line_start == std::string::npos ? end : end - line_start - 1);
    const std::string line_column = "line " + std::to_string(line) + ", column " + std::to_string(column);
    if (ex.id == 406) {  // number overflow: JSON has no NaN/inf literal, so they arrive as 1e999
      // Reported before the number is stored: name the element it would have been.
      const std::string feature = path(/*pending_element=*/true);
      const std::string where = feature.empty() ? line_column : feature + " (" + line_column + ")";
      failure_ = source_ + ": " + where + ": the number " + printable(last_token, 40) +
                 " is not finite (it overflows a double: JSON has no NaN or infinity); write a "
                 "finite number";
      return false;
    }
    // nlohmann says "[json.exception.parse_error.101] parse error at line L, column C: what".
    std::string detail = ex.what();
    const std::size_t bracket = detail.find("] ");
    if (bracket != std::string::npos) detail = detail.substr(bracket + 2);
    const std::size_t colon = detail.find(": ");
    if (detail.rfind("parse error", 0) == 0 && colon != std::string::npos) detail = detail.substr(colon + 2);
    // A syntax error sits between values: the last feature read is only a hint of where.
    const std::string feature = path();
    const std::string where = feature.empty() ? line_column : line_column + " (near " + feature + ")";
    // The detail quotes the text last read: escaped, so that no raw invalid byte is printed.
    detail = printable(detail, 300);
    if (detail.find("UTF-8") != std::string::npos)
      failure_ = source_ + ": " + where + ": invalid UTF-8 (" + detail +
                 "); save the map as UTF-8 (the file is in another encoding, or damaged)";
    else
      failure_ = source_ + ": " + where + ": invalid JSON: " + detail +
                 "; fix the JSON syntax there (a missing comma, quote or bracket is the usual "
                 "cause)";
    return false;
  }

  json& root() { return root_; }
  /// The syntax error that stopped the parse, if any.
  const std::optional<std::string>& failure() const { return failure_; }
  /// Keys given twice in one object (the parse went on).
  const std::vector<std::string>& duplicates() const { return duplicates_; }

 private:
  struct Frame {
    json* container;    ///< stable: a parent never grows while a child is open
    std::string key;    ///< object: the key whose value comes next
    std::size_t count;  ///< array: elements started so far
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
  std::vector<std::string> duplicates_;
};

// ---- exact geometry for the start/obstacle check -------------------------------------------
// Every double is a rational, so these predicates are exact: a start a hair outside an
// obstacle is accepted, one touching it is not.

using Q = mpq_class;

int orientation(const Vec2& a, const Vec2& b, const Vec2& c) {
  const Q v = (Q(b.x) - a.x) * (Q(c.y) - a.y) - (Q(b.y) - a.y) * (Q(c.x) - a.x);
  return sgn(v);
}

bool on_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  return orientation(a, b, p) == 0 && std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) &&
         std::min(a.y, b.y) <= p.y && p.y <= std::max(a.y, b.y);
}

bool segments_meet(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const int o1 = orientation(a, b, c), o2 = orientation(a, b, d);
  const int o3 = orientation(c, d, a), o4 = orientation(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  return on_segment(c, a, b) || on_segment(d, a, b) || on_segment(a, c, d) || on_segment(b, c, d);
}

/// p inside the simple polygon or on its boundary.
bool inside_or_on(const Vec2& p, const std::vector<Vec2>& polygon) {
  bool inside = false;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Vec2& a = polygon[i];
    const Vec2& b = polygon[(i + 1) % polygon.size()];
    if (on_segment(p, a, b)) return true;
    // Crossing number with the half-open rule on y; the side test is an exact orientation.
    if ((a.y > p.y) != (b.y > p.y)) {
      const int side = orientation(a, b, p);
      if ((b.y > a.y && side > 0) || (b.y < a.y && side < 0)) inside = !inside;
    }
  }
  return inside;
}

Q squared_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Q dx = Q(b.x) - a.x, dy = Q(b.y) - a.y;
  const Q length2 = dx * dx + dy * dy;
  Q t = length2 == 0 ? Q(0) : ((Q(p.x) - a.x) * dx + (Q(p.y) - a.y) * dy) / length2;
  if (t < 0) t = 0;
  if (t > 1) t = 1;
  const Q ex = Q(a.x) + t * dx - p.x, ey = Q(a.y) + t * dy - p.y;
  return ex * ex + ey * ey;
}

/// The closed disk (radius ≥ 0) meets the closed polygon.
bool disk_meets(const Vec2& centre, double radius, const std::vector<Vec2>& polygon) {
  if (inside_or_on(centre, polygon)) return true;
  const Q r2 = Q(radius) * Q(radius);
  for (std::size_t i = 0; i < polygon.size(); ++i)
    if (squared_distance(centre, polygon[i], polygon[(i + 1) % polygon.size()]) <= r2) return true;
  return false;
}

/// Two closed simple polygons meet (share at least one point).
bool polygons_meet(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j)
      if (segments_meet(a[i], a[(i + 1) % a.size()], b[j], b[(j + 1) % b.size()])) return true;
  return inside_or_on(a.front(), b) || inside_or_on(b.front(), a);  // one inside the other
}

// ---- DOM → Map -----------------------------------------------------------------------------

/// Thrown right after a problem is recorded, to abandon the feature being read; guard()
/// catches it so that reading goes on with the next feature and every problem is found.
struct Abandon {};

/// Farthest a WGS-84 position may lie from the origin: the local frame is a tangent plane,
/// whose distances are off by more than 0.01 % (cos(d/R)) beyond 100 km.
constexpr double kMaxLonLatDistanceM = 1e5;

class MapReader {
 public:
  explicit MapReader(std::string source) : source_(std::move(source)) {}

  /// Reads everything it can; the map is only meaningful when problems() is empty.
  Map read(const json& root) {
    Map map;
    map.source = source_;
    if (!root.is_object()) {
      report("(top level)", "a map must be a JSON object {…} (got " + describe(root) + ")",
             "write the map as one object with name, sensor, motion, landmarks, target, start");
      return map;
    }
    check_keys(
        root, "",
        {"name", "origin", "sensor", "motion", "landmarks", "target", "targets", "start", "obstacles"});

    guard([&] {
      const json& name = required(root, "", "name", "add \"name\": \"my map\"");
      if (!name.is_string())
        fail("name", "must be a string (got " + describe(name) + ")", "write \"name\": \"my map\"");
      map.name = name.get<std::string>();
      if (map.name.empty()) fail("name", "is empty", "give the map a name");
      for (const char c : map.name)
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F)
          fail("name",
               "the name " + quote_json(map.name) + " holds a control character (NUL, newline, tab …)",
               "remove it: the name titles the figures and names the mission files");
      if (map.name.size() > kMaxIdBytes)
        fail("name",
             "the name " + quote_json(map.name) + " is longer than " + std::to_string(kMaxIdBytes) + " bytes",
             "give the map a shorter name");
    });

    // Before everything else: lonlat positions need it.
    if (root.contains("origin")) {
      origin_ = Origin::Invalid;
      guard([&] {
        map.origin = read_origin(root.at("origin"));
        frame_.emplace(*map.origin);
        origin_ = Origin::Valid;
      });
    }
    guard([&] {
      map.sensor = read_sensor(
          required(root, "", "sensor",
                   "add \"sensor\": {\"range_min_m\": 2, \"range_max_m\": 15, \"half_aperture_deg\": 20}"));
    });
    guard([&] {
      map.motion = read_motion(required(root, "", "motion",
                                        "add \"motion\": {\"heading_error_deg\": 5, "
                                        "\"speed_mps\": 1, \"speed_error\": 0.1}"));
    });

    guard([&] {
      const json& landmarks =
          required(root, "", "landmarks", "add \"landmarks\": [{\"id\": \"L1\", \"point\": [x, y]}]");
      if (!landmarks.is_array())
        fail("landmarks", "must be an array of landmarks (got " + describe(landmarks) + ")",
             "write \"landmarks\": [{\"id\": \"L1\", \"point\": [x, y]}, …]");
      if (landmarks.empty())
        fail("landmarks", "the list is empty",
             "add at least one landmark: the plan relocates the vehicle on landmarks");
      if (landmarks.size() > kMaxLandmarks)
        fail("landmarks",
             "has " + std::to_string(landmarks.size()) + " landmarks, more than the " +
                 std::to_string(kMaxLandmarks) + " allowed",
             "keep the landmarks of the mission area (the planner's graph grows with every landmark)");
      for (std::size_t i = 0; i < landmarks.size(); ++i)
        guard([&] { map.landmarks.push_back(read_landmark(landmarks[i], "landmarks", i)); });
    });

    guard([&] {
      // Exactly one of "target" (one object) and "targets" (a tour: an array of such objects).
      if (root.contains("target") && root.contains("targets"))
        fail("targets", "the map has both \"target\" and \"targets\"",
             "keep one: \"target\" for one target, \"targets\": [ … ] for a tour");
      if (!root.contains("targets")) {
        map.target() = read_landmark(
            required(root, "", "target",
                     "add \"target\": {\"id\": \"T\", \"point\": [x, y]} (or \"targets\": [ … ] for a tour)"),
            "target", std::nullopt);
        return;
      }
      const json& targets = root.at("targets");
      if (!targets.is_array())
        fail("targets", "must be an array of targets (got " + describe(targets) + ")",
             "write \"targets\": [{\"id\": \"T1\", \"point\": [x, y]}, …]");
      if (targets.empty())
        fail("targets", "the list is empty", "give at least one target (or use \"target\": { … })");
      map.targets.clear();
      for (std::size_t i = 0; i < targets.size(); ++i)
        guard([&] { map.targets.push_back(read_landmark(targets[i], "targets", i)); });
      if (map.targets.empty()) map.targets.resize(1);  // every target had a problem (reported)
    });
    const bool start_ok = guard(
        [&] { map.start = read_start(required(root, "", "start", "add \"start\": {\"point\": [x, y]}")); });

    std::vector<std::string> obstacle_paths;  // of the obstacles read, for messages
    if (root.contains("obstacles")) {
      guard([&] {
        const json& obstacles = root.at("obstacles");
        if (!obstacles.is_array())
          fail("obstacles", "must be an array of obstacles (got " + describe(obstacles) + ")",
               "write \"obstacles\": [{\"id\": \"O1\", \"polygon\": [[x, y], …]}]");
        for (std::size_t i = 0; i < obstacles.size(); ++i)
          guard([&] {
            map.obstacles.push_back(read_obstacle(obstacles[i], i));
            obstacle_paths.push_back(element_path(obstacles[i], "obstacles[" + std::to_string(i) + "]"));
          });
      });
    }
    if (start_ok)
      for (std::size_t i = 0; i < map.obstacles.size(); ++i)
        check_start_clear(map.start, map.obstacles[i], obstacle_paths[i]);
    return map;
  }

  /// Every problem found, in reading order, each "<file>: <feature>: <what>; <fix>".
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  enum class Origin { Absent, Valid, Invalid };

  void report(const std::string& path, const std::string& what, const std::string& fix) {
    problems_.push_back(source_ + ": " + path + ": " + what + "; " + fix);
  }

  [[noreturn]] void fail(const std::string& path, const std::string& what, const std::string& fix) {
    report(path, what, fix);
    throw Abandon{};
  }

  /// Runs `read`; false if it abandoned its feature (its problems are recorded).
  template <class F>
  bool guard(F&& read) {
    try {
      read();
      return true;
    } catch (const Abandon&) {
      return false;
    }
  }

  /// Reports keys not in `allowed` (each one, suggesting the closest allowed key); the
  /// known keys are still read.
  void check_keys(const json& object, const std::string& path, const std::vector<std::string>& allowed) {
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

  const json& required(const json& object, const std::string& path, const std::string& key,
                       const std::string& fix) {
    if (!object.contains(key)) {
      // A typo of this key was already reported with the suggestion: one problem, one line.
      if (suggested_.count(child(path, key)) != 0) throw Abandon{};
      fail(child(path, key), "is missing", fix);
    }
    return object.at(key);
  }

  void require_object(const json& j, const std::string& path, const std::string& example) {
    if (!j.is_object())
      fail(path, "must be an object {…} (got " + describe(j) + ")", "write it as " + example);
  }

  /// A finite JSON number (never a string holding one: types are part of the format).
  double number(const json& j, const std::string& path, const std::string& unit) {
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

  double field(const json& object, const std::string& path, const std::string& key, const std::string& unit,
               const std::string& fix_if_missing) {
    return number(required(object, path, key, fix_if_missing), child(path, key), unit);
  }

  /// A length is 0 or at least 1 µm: the exact arcs of a smaller radius (range_min_m 5e-324, a
  /// start radius of 1e-300) cannot be certified, and no sonar or fix is that precise.
  void check_not_tiny(double v, const std::string& path) {
    if (v > 0 && v < kMinLengthM)
      fail(path, "is " + format_number(v) + " m: more than 0 but less than 1e-6 m (a micrometre)",
           "write 0, or a length of at least 1e-6 m (arcs of a smaller radius cannot be certified)");
  }

  void check_length(double v, const std::string& path) {
    if (v > kMaxCoordinateM)
      fail(path, "is " + format_number(v) + " m, more than the 1e7 m limit",
           "use metres of a local frame (a mission area, not a planet)");
  }

  void check_non_negative(double v, const std::string& path, const std::string& fix) {
    if (v < 0) fail(path, "must be ≥ 0 (got " + format_number(v) + ")", fix);
    check_not_tiny(v, path);
    check_length(v, path);
  }

  GeoOrigin read_origin(const json& j) {
    require_object(j, "origin", "{\"lat\": 48.38, \"lon\": -4.49}");
    check_keys(j, "origin", {"lat", "lon"});
    GeoOrigin origin;
    bool ok = guard([&] {
      origin.lat_deg = field(j, "origin", "lat", "degrees", "add \"lat\": latitude in degrees (WGS-84)");
      if (origin.lat_deg < -90 || origin.lat_deg > 90)
        fail("origin.lat", "must be in [-90, 90] degrees (got " + format_number(origin.lat_deg) + ")",
             "check that lat and lon are not swapped");
    });
    ok = guard([&] {
           origin.lon_deg =
               field(j, "origin", "lon", "degrees", "add \"lon\": longitude in degrees (WGS-84)");
           if (origin.lon_deg < -180 || origin.lon_deg > 180)
             fail("origin.lon", "must be in [-180, 180] degrees (got " + format_number(origin.lon_deg) + ")",
                  "give the longitude in degrees East, between -180 and 180");
         }) &&
         ok;
    if (!ok) throw Abandon{};
    return origin;
  }

  Sensor read_sensor(const json& j) {
    require_object(j, "sensor", "{\"range_min_m\": 2, \"range_max_m\": 15, \"half_aperture_deg\": 20}");
    check_keys(j, "sensor", {"range_min_m", "range_max_m", "half_aperture_deg"});
    Sensor s;
    const bool min_ok = guard([&] {
      s.range_min_m = field(j, "sensor", "range_min_m", "metres",
                            "add \"range_min_m\": the blind range of the sonar in metres (0 if none)");
      check_non_negative(s.range_min_m, "sensor.range_min_m",
                         "a range cannot be negative; use 0 for a sonar without a blind zone");
    });
    const bool max_ok = guard([&] {
      s.range_max_m = field(j, "sensor", "range_max_m", "metres",
                            "add \"range_max_m\": the maximum detection range in metres");
      if (!(s.range_max_m > 0))
        fail("sensor.range_max_m", "must be > 0 (got " + format_number(s.range_max_m) + ")",
             "give the maximum detection range of the sonar in metres");
      check_length(s.range_max_m, "sensor.range_max_m");
      check_not_tiny(s.range_max_m, "sensor.range_max_m");
    });
    guard([&] {
      s.half_aperture_deg = field(j, "sensor", "half_aperture_deg", "degrees",
                                  "add \"half_aperture_deg\": HALF the beam width in degrees");
      if (!(s.half_aperture_deg > 0 && s.half_aperture_deg <= 180))
        fail("sensor.half_aperture_deg",
             "must be in (0, 180] degrees (got " + format_number(s.half_aperture_deg) + ")",
             "it is HALF the beam width: a 40° sonar has half_aperture_deg 20, and 180 means "
             "all around (range-only)");
    });
    if (min_ok && max_ok && s.range_min_m >= s.range_max_m)
      report("sensor.range_min_m",
             "must be < range_max_m (got " + format_number(s.range_min_m) + " ≥ " +
                 format_number(s.range_max_m) + ")",
             "make range_min_m smaller than range_max_m");
    return s;
  }

  Motion read_motion(const json& j) {
    require_object(j, "motion", "{\"heading_error_deg\": 5, \"speed_mps\": 1, \"speed_error\": 0.1}");
    check_keys(j, "motion", {"heading_error_deg", "speed_mps", "speed_error", "max_leg_length_m"});
    Motion m;
    guard([&] {
      m.heading_error_deg = field(j, "motion", "heading_error_deg", "degrees",
                                  "add \"heading_error_deg\": the compass error half width α");
      if (!(m.heading_error_deg >= 0 && m.heading_error_deg < 90))
        fail("motion.heading_error_deg",
             "must be in [0, 90) degrees (got " + format_number(m.heading_error_deg) + ")",
             "it is the half width α of the compass error, δ ∈ [−α, α] (the paper uses 5)");
    });
    guard([&] {
      m.speed_mps = field(j, "motion", "speed_mps", "metres per second",
                          "add \"speed_mps\": the commanded speed in m/s");
      if (!(m.speed_mps > 0))
        fail("motion.speed_mps", "must be > 0 (got " + format_number(m.speed_mps) + ")",
             "give the commanded speed in m/s (about 1 for a small AUV)");
      if (m.speed_mps < kMinSpeedMps || m.speed_mps > 1e3)
        fail("motion.speed_mps", "must be in [0.001, 1000] m/s (got " + format_number(m.speed_mps) + ")",
             "give the commanded speed in m/s (about 1 for a small AUV): the plan's leg durations are "
             "distance / speed and must be finite");
    });
    guard([&] {
      m.speed_error = field(j, "motion", "speed_error", "a fraction of speed_mps",
                            "add \"speed_error\": the relative speed error (0.1 for ±10 %)");
      if (!(m.speed_error >= 0 && m.speed_error < 1))
        fail("motion.speed_error", "must be in [0, 1) (got " + format_number(m.speed_error) + ")",
             "it is a fraction of speed_mps: 0.1 means the speed is within ±10 %");
    });
    if (j.contains("max_leg_length_m"))
      guard([&] {
        const double length = number(j.at("max_leg_length_m"), "motion.max_leg_length_m", "metres");
        if (!(length > 0))
          fail("motion.max_leg_length_m", "must be > 0 (got " + format_number(length) + ")",
               "give the longest leg in metres, or remove the key for unbounded legs");
        check_length(length, "motion.max_leg_length_m");
        check_not_tiny(length, "motion.max_leg_length_m");
        m.max_leg_length_m = length;
      });
    return m;
  }

  /// A local point [x, y] in metres.
  Vec2 point(const json& j, const std::string& path) {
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
    if (origin_ == Origin::Valid && std::hypot(p.x, p.y) > kMaxGeoDistanceM)
      fail(path,
           "the point [" + format_number(p.x) + ", " + format_number(p.y) +
               "] is more than 1000 km from the geodetic origin",
           "with an origin, local points must lie within 1000 km of it (the layers are "
           "geo-referenced through a tangent plane); check the coordinates or the origin");
    return p;
  }

  /// The local frame for a WGS-84 position; abandons (reporting once at `path`) without an
  /// origin, and silently when the origin itself is wrong (that problem is already listed).
  const LocalFrame& frame_for(const std::string& path) {
    if (origin_ == Origin::Absent)
      fail(path, "a WGS-84 position needs the map's origin to become local metres",
           "add \"origin\": {\"lat\": …, \"lon\": …} to the map, or give local metres "
           "(\"point\": [x, y], \"polygon\": [[x, y], …])");
    if (origin_ == Origin::Invalid) throw Abandon{};
    return *frame_;
  }

  /// A WGS-84 position [lon, lat] in degrees (GeoJSON order), converted to local metres.
  Vec2 lonlat_point(const json& j, const std::string& path) {
    const LocalFrame& frame = frame_for(path);
    if (!j.is_array() || j.size() != 2)
      fail(path, "must be a WGS-84 position [lon, lat] in degrees (got " + describe(j) + ")",
           "write it as [lon, lat], longitude first as in GeoJSON, e.g. [-81.8, 24.55]");
    LonLat g;
    const bool ok = guard([&] {
      g.lon_deg = number(j[0], path + "[0]", "degrees of longitude");
      if (g.lon_deg < -180 || g.lon_deg > 180)
        fail(path + "[0]",
             "a longitude must be in [-180, 180] degrees (got " + format_number(g.lon_deg) + ")",
             "write [lon, lat], longitude first, in degrees East");
    });
    const bool lat_ok = guard([&] {
      g.lat_deg = number(j[1], path + "[1]", "degrees of latitude");
      if (g.lat_deg < -90 || g.lat_deg > 90)
        fail(path + "[1]", "a latitude must be in [-90, 90] degrees (got " + format_number(g.lat_deg) + ")",
             "write [lon, lat]: longitude first, then latitude");
    });
    if (!(ok && lat_ok)) throw Abandon{};
    const auto distance_m = [&frame](const LonLat& q) -> std::optional<double> {
      try {
        const Vec2 p = frame.to_local(q);
        return std::hypot(p.x, p.y);
      } catch (const Error&) {
        return std::nullopt;  // farther than a local frame converts
      }
    };
    const std::optional<double> d = distance_m(g);
    if (d && *d <= kMaxLonLatDistanceM) return frame.to_local(g);
    const LonLat swapped{g.lat_deg, g.lon_deg};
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

  /// A simple polygon, counter-clockwise (a clockwise one is reversed); vertices in local
  /// metres, or WGS-84 [lon, lat] when `geodetic`.
  std::vector<Vec2> polygon(const json& j, const std::string& path, bool geodetic) {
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
      ok = guard([&] { vertices.push_back(geodetic ? lonlat_point(j[i], vertex) : point(j[i], vertex)); }) &&
           ok;
    }
    if (!ok) throw Abandon{};
    if (all_collinear(vertices))  // geometry would call it self-intersecting: say it plainly
      fail(path, "the polygon has zero area (all its vertices lie on one line)",
           "give at least 3 vertices that are not on one line");
    if (const std::optional<std::string> problem = geometry::polygon_problem(vertices))
      fail(path, *problem,
           "give a simple polygon with at least 3 distinct vertices, without repeating the first "
           "vertex at the end");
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

  /// Exactly one of "point", "polygon" (local metres), "lonlat", "lonlat_polygon" (WGS-84).
  std::vector<Vec2> shape(const json& j, const std::string& path) {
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

  /// Path of an array element or the target, with its id when it has a readable one, e.g.
  /// landmarks[3] (id "L4"): users think in ids, JSON tools in indices.
  static std::string element_path(const json& j, const std::string& base) {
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
    for (const char c : value)
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F)
        fail(child(path, "id"),
             "the id " + quote_json(value) + " holds a control character (NUL, newline, tab …)",
             "remove it: ids name layers, the plan's legs table and the SVG labels");
    if (value.size() > kMaxIdBytes)
      fail(child(path, "id"),
           "the id " + quote_json(value) + " is longer than " + std::to_string(kMaxIdBytes) + " bytes",
           "give it a shorter name");
    // Landmarks, the target and obstacles share one id space: plans and layers name them.
    const auto [it, inserted] = ids_.emplace(value, path);
    if (!inserted)
      fail(child(path, "id"), "duplicate id " + quote_json(value) + " (already used by " + it->second + ")",
           "give every landmark, every target and every obstacle its own id");
    return value;
  }

  Landmark read_landmark(const json& j, const std::string& list, std::optional<std::size_t> index) {
    const std::string base = index ? list + "[" + std::to_string(*index) + "]" : list;
    require_object(j, base, "{\"id\": \"L1\", \"point\": [x, y]}");
    const std::string path = element_path(j, base);
    check_keys(j, path, {"id", "point", "polygon", "lonlat", "lonlat_polygon", "position_error_m"});
    Landmark landmark;
    bool ok = guard([&] { landmark.id = read_id(j, path); });
    ok = guard([&] { landmark.shape = shape(j, path); }) && ok;
    if (j.contains("position_error_m"))
      ok = guard([&] {
             landmark.position_error_m =
                 number(j.at("position_error_m"), child(path, "position_error_m"), "metres");
             check_non_negative(landmark.position_error_m, child(path, "position_error_m"),
                                "it is the radius of the charted position's uncertainty (0 if exact)");
           }) &&
           ok;
    if (!ok) throw Abandon{};
    return landmark;
  }

  Start read_start(const json& j) {
    require_object(j, "start", "{\"point\": [x, y], \"radius_m\": 2}");
    check_keys(j, "start", {"point", "radius_m", "polygon", "lonlat", "lonlat_polygon"});
    Start start;
    bool ok = guard([&] { start.shape = shape(j, "start"); });
    if (j.contains("radius_m"))
      ok = guard([&] {
             if (ok && !start.is_point())
               fail("start.radius_m", "only applies to a point start",
                    "remove radius_m, or give a point with radius_m instead of the polygon");
             start.radius_m = number(j.at("radius_m"), "start.radius_m", "metres");
             check_non_negative(start.radius_m, "start.radius_m",
                                "it is the radius of the initial position uncertainty (0 if exact)");
           }) &&
           ok;
    if (!ok) throw Abandon{};
    return start;
  }

  Obstacle read_obstacle(const json& j, std::size_t index) {
    const std::string base = "obstacles[" + std::to_string(index) + "]";
    require_object(j, base, "{\"id\": \"O1\", \"polygon\": [[x, y], …]}");
    const std::string path = element_path(j, base);
    check_keys(j, path, {"id", "polygon", "lonlat_polygon"});
    Obstacle obstacle;
    bool ok = guard([&] { obstacle.id = read_id(j, path); });
    ok = guard([&] {
           const bool local = j.contains("polygon"), geodetic = j.contains("lonlat_polygon");
           if (local && geodetic)
             fail(path, "has both polygon and lonlat_polygon", "keep exactly one of them");
           if (!local && !geodetic)
             fail(child(path, "polygon"), "is missing",
                  "add \"polygon\": [[x, y], …] (or, with an origin, \"lonlat_polygon\": [[lon, lat], …])");
           const std::string key = local ? "polygon" : "lonlat_polygon";
           obstacle.polygon = polygon(j.at(key), child(path, key), geodetic);
         }) &&
         ok;
    if (!ok) throw Abandon{};
    return obstacle;
  }

  /// The vehicle cannot start where it must not be: the start set (point, disk or polygon)
  /// may not meet an obstacle (closed sets: touching counts).
  void check_start_clear(const Start& start, const Obstacle& obstacle, const std::string& obstacle_path) {
    const std::string fix =
        "move the start out of the obstacle (the vehicle cannot be there), or "
        "correct the polygon of " +
        obstacle_path;
    if (start.is_point()) {
      const Vec2& p = start.shape.front();
      const std::string where = "[" + format_number(p.x) + ", " + format_number(p.y) + "]";
      if (inside_or_on(p, obstacle.polygon))
        report("start", "the start point " + where + " lies inside obstacle " + quote_json(obstacle.id), fix);
      else if (start.radius_m > 0 && disk_meets(p, start.radius_m, obstacle.polygon))
        report("start",
               "the start disk (centre " + where + ", radius_m " + format_number(start.radius_m) +
                   ") meets obstacle " + quote_json(obstacle.id),
               fix);
    } else if (polygons_meet(start.shape, obstacle.polygon)) {
      report("start", "the start polygon meets obstacle " + quote_json(obstacle.id), fix);
    }
  }

  std::string source_;
  std::map<std::string, std::string> ids_;  ///< id → feature path of its first use
  Origin origin_ = Origin::Absent;
  std::optional<LocalFrame> frame_;
  std::vector<std::string> problems_;
  std::set<std::string> suggested_;  ///< feature paths suggested for an unknown key
};

std::string joined_lines(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& line : lines) out += (out.empty() ? "" : "\n") + line;
  return out;
}

}  // namespace

MapDiagnosis diagnose_map_text(const std::string& json_text, const std::string& source) {
  MapDiagnosis diagnosis;
  DomBuilder builder(json_text, source);
  const bool ok = json::sax_parse(json_text, &builder, json::input_format_t::json,
                                  /*strict=*/true, /*ignore_comments=*/false);
  diagnosis.problems = builder.duplicates();
  if (!ok || builder.failure()) {
    // The document is broken: what follows the syntax error cannot be checked.
    diagnosis.problems.push_back(builder.failure().value_or(source + ": invalid JSON; check the file"));
    return diagnosis;
  }
  // 1e-400 reads as 0 and 5e-324 as a subnormal without a word from the JSON parser: refused
  // here (no coordinate, length, angle or speed of a map is meaningful at that size).
  const BadNumber bad = first_bad_json_number(json_text);
  if (bad.kind == BadNumber::Underflow || bad.kind == BadNumber::Subnormal) {
    diagnosis.problems.push_back(source + ": " + line_column(json_text, bad.offset) + ": " +
                                 bad_number_message(bad));
    return diagnosis;
  }
  MapReader reader(source);
  Map map = reader.read(builder.root());
  diagnosis.problems.insert(diagnosis.problems.end(), reader.problems().begin(), reader.problems().end());
  if (diagnosis.problems.empty()) diagnosis.map = std::move(map);
  return diagnosis;
}

MapDiagnosis diagnose_map(const std::string& path) {
  MapDiagnosis diagnosis;
  std::string text;
  try {
    text = read_user_file(path, "map file", kMaxMapBytes);
  } catch (const Error& e) {
    diagnosis.problems.push_back(e.what());
    return diagnosis;
  }
  return diagnose_map_text(text, path);
}

Map parse_map(const std::string& json_text, const std::string& source) {
  MapDiagnosis diagnosis = diagnose_map_text(json_text, source);
  if (!diagnosis.map) throw Error(joined_lines(diagnosis.problems));
  return std::move(*diagnosis.map);
}

Map read_map(const std::string& path) {
  MapDiagnosis diagnosis = diagnose_map(path);
  if (!diagnosis.map) throw Error(joined_lines(diagnosis.problems));
  return std::move(*diagnosis.map);
}

}  // namespace revisit::io
