#include "revisit/io/map/map_reader.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "exact_predicates.h"
#include "feature_reader.h"
#include "map_json.h"
#include "revisit/core/error.h"
#include "revisit/io/files/user_file.h"

namespace revisit::io::map {
namespace {

using namespace detail;

/// Most landmarks of a map: the exact work grows with them.
constexpr std::size_t kMaxLandmarks = 5000;
/// Slowest commanded speed (m/s): leg durations (distance / speed) must stay finite numbers.
constexpr double kMinSpeedMps = 1e-3;

/// Reads a map's schema (DESIGN.md §6): the top level, origin, sensor, motion, landmarks,
/// targets, start and obstacles, each with the feature kit of FeatureReader.
class MapReader : public FeatureReader {
 public:
  using FeatureReader::FeatureReader;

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

    read_name(root, map);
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

    read_landmarks(root, map);
    read_targets(root, map);
    const bool start_ok = guard(
        [&] { map.start = read_start(required(root, "", "start", "add \"start\": {\"point\": [x, y]}")); });

    const std::vector<std::string> obstacle_paths = read_obstacles(root, map);
    if (start_ok)
      for (std::size_t i = 0; i < map.obstacles.size(); ++i)
        check_start_clear(map.start, map.obstacles[i], obstacle_paths[i]);
    return map;
  }

 private:
  void read_name(const json& root, Map& map) {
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
      if (map.name.find('/') != std::string::npos || map.name == "." || map.name == "..")
        fail("name", "the name " + quote_json(map.name) + " is not a file name (it holds '/', or is . or ..)",
             "remove the '/': the name names the mission files (export writes <name>.bhv)");
      if (map.name.size() > files::kMaxIdBytes)
        fail("name",
             "the name " + quote_json(map.name) + " is longer than " + std::to_string(files::kMaxIdBytes) +
                 " bytes",
             "give the map a shorter name");
    });
  }

  void read_landmarks(const json& root, Map& map) {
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
  }

  /// Exactly one of "target" (one object) and "targets" (a tour: an array of such objects).
  void read_targets(const json& root, Map& map) {
    guard([&] {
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
  }

  /// The obstacles, and the path of each read (for messages).
  std::vector<std::string> read_obstacles(const json& root, Map& map) {
    std::vector<std::string> obstacle_paths;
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
    return obstacle_paths;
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
    check_keys(j, "motion",
               {"heading_error_deg", "speed_mps", "speed_error", "max_leg_length_m", "current_mps"});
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
    if (j.contains("current_mps"))
      guard([&] {
        m.current_mps = number(j.at("current_mps"), "motion.current_mps", "metres per second");
        try {
          check_current_mps(m);
        } catch (const Error& e) {
          fail("motion.current_mps", e.detail(), "or remove motion.current_mps for still water");
        }
      });
    return m;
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
  const files::BadNumber bad = files::first_bad_json_number(json_text);
  if (bad.kind == files::BadNumber::Underflow || bad.kind == files::BadNumber::Subnormal) {
    diagnosis.problems.push_back(source + ": " + files::line_column(json_text, bad.offset) + ": " +
                                 files::bad_number_message(bad));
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
    text = files::read_user_file(path, "map file", files::kMaxMapBytes);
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

}  // namespace revisit::io::map
