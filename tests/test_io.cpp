// Tests of the io module's map reader (bad maps as data, good maps, the default map) and SVG
// figures; outputs, GeoJSON, plan.json and the importers are in test_io_outputs.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <queue>
#include <random>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "io_test_util.h"
#include "revisit/core/error.h"
#include "revisit/io/files/output.h"
#include "revisit/io/files/user_file.h"
#include "revisit/io/geodesy/geo.h"
#include "revisit/io/import/import.h"
#include "revisit/io/layers/geojson.h"
#include "revisit/io/layers/svg.h"
#include "revisit/io/map/map_reader.h"
#include "revisit/io/plan/plan_file.h"
#include "rfc7946_check.h"

namespace fs = std::filesystem;
using namespace revisit;

namespace {

const std::string kSourceDir = REVISIT_SOURCE_DIR;
const std::string kBadDir = kSourceDir + "/tests/data/bad/";
const std::string kGoodDir = kSourceDir + "/tests/data/good/";

using revisit::testing::error_message;
using revisit::testing::twice_signed_area;

// ---- bad maps: one row per file ----------------------------------------------------------

struct BadMap {
  const char* file;     ///< in tests/data/bad/
  const char* feature;  ///< the feature path the message must name
  const char* what;     ///< what is wrong (or the fix), as the message must say it
};

const BadMap kBadMaps[] = {
    {"missing_sensor.json", "sensor: ", "is missing"},
    {"range_min_ge_max.json", "sensor.range_min_m", "must be < range_max_m (got 20 ≥ 15)"},
    {"half_aperture_zero.json", "sensor.half_aperture_deg", "(0, 180] degrees (got 0)"},
    {"half_aperture_200.json", "sensor.half_aperture_deg", "(got 200)"},
    {"self_intersecting.json", "landmarks[1] (id \"L2\").polygon", "intersects itself"},
    {"duplicate_id.json", "landmarks[1] (id \"L1\").id", "duplicate id \"L1\" (already used by landmarks[0]"},
    {"nan_1e999.json", "sensor.range_max_m (line 4, column", "1e999 is not finite"},
    {"nan_in_polygon.json", "landmarks[1].polygon[2][0] (line 6", "not finite"},
    {"unknown_key_typo.json", "sensor.range_max: unknown key", "did you mean range_max_m?"},
    {"unknown_top_level_key.json", "obstacle: unknown key", "did you mean obstacles?"},
    {"broken_json.json", "line 4, column 10 (near sensor)", "invalid JSON"},
    {"wrong_type.json", "motion.speed_mps",
     "must be a number (got the string \"1.0\"); write it without quotes: 1.0"},
    {"empty_landmarks.json", "landmarks: ", "the list is empty"},
    {"negative_range.json", "sensor.range_min_m", "must be ≥ 0 (got -1)"},
    {"heading_error_95.json", "motion.heading_error_deg", "[0, 90) degrees (got 95)"},
    {"point_and_polygon.json", "landmarks[0] (id \"L1\")", "has both point and polygon"},
    {"zero_area_polygon.json", "landmarks[1] (id \"L2\").polygon", "zero area"},
    {"speed_error_one.json", "motion.speed_error", "must be in [0, 1) (got 1)"},
    {"current_at_slowest_speed.json", "motion.current_mps",
     "0.9 m/s is not below the slowest speed through the water, 0.9 m/s"},
    {"current_negative.json", "motion.current_mps", "must be a finite current magnitude >= 0 m/s (got -0.1)"},
    {"speed_zero.json", "motion.speed_mps", "must be > 0 (got 0)"},
    {"lat_out_of_range.json", "origin.lat", "[-90, 90]"},
    {"lon_out_of_range.json", "origin.lon", "[-180, 180]"},
    {"coordinate_too_large.json", "landmarks[0] (id \"L1\").point", "more than 1e7 m"},
    {"start_neither.json", "start: ", "has neither point nor polygon"},
    {"negative_position_error.json", "landmarks[0] (id \"L1\").position_error_m", "must be ≥ 0"},
    {"zero_max_leg.json", "motion.max_leg_length_m", "must be > 0"},
    {"missing_id.json", "landmarks[1].id", "is missing"},
    {"target_id_clash.json", "target (id \"L2\").id", "duplicate id \"L2\""},
    {"radius_with_polygon.json", "start.radius_m", "only applies to a point start"},
    {"closed_ring.json", "landmarks[1] (id \"L2\").polygon", "same point"},
    {"point_wrong_arity.json", "target (id \"T\").point", "must be a point [x, y]"},
    {"obstacle_without_polygon.json", "obstacles[0] (id \"O1\").polygon", "is missing"},
    {"missing_motion_field.json", "motion.speed_error", "is missing"},
    {"numeric_id.json", "landmarks[0].id", "must be a string (got the number 7)"},
    {"not_an_object.json", "(top level)", "must be a JSON object"},
    {"duplicate_key.json", "sensor.range_max_m", "appears twice"},
    {"huge_coordinate_1e9.json", "start.point", "more than 1e7 m"},
    {"start_in_obstacle.json", "start: ", "lies inside obstacle \"reef\""},
    {"start_disk_meets_obstacle.json",
     "start: ", "start disk (centre [0, 20], radius_m 3) meets obstacle \"reef\""},
    {"target_missing.json", "target: ", "is missing"},
    {"heading_error_90.json", "motion.heading_error_deg", "[0, 90) degrees (got 90)"},
    {"lonlat_without_origin.json", "landmarks[1] (id \"L2\").lonlat", "needs the map's origin"},
    {"lonlat_swapped.json", "landmarks[1] (id \"W1\").lonlat", "did you swap them?"},
    {"lonlat_latitude_95.json", "obstacles[0] (id \"O1\").lonlat_polygon[2][1]",
     "latitude must be in [-90, 90]"},
    {"lonlat_too_far.json", "landmarks[1] (id \"W1\").lonlat", "km from the origin, more than the 100 km"},
    {"landmarks_not_array.json", "landmarks: ", "must be an array of landmarks (got an object)"},
    {"negative_range_max.json", "sensor.range_max_m", "must be > 0 (got -15)"},
    // Issue 16: hostile input.
    {"id_with_nul.json", "landmarks[0] (id \"L\\x001\").id", "holds a control character"},
    {"id_with_newline.json", "landmarks[0] (id \"L1\\nL9\").id", "holds a control character"},
    {"id_too_long.json", ".id", "is longer than 200 bytes"},
    {"invalid_utf8.json", "line 2, column 16 (near name)", "invalid UTF-8"},
    {"range_min_subnormal.json", "line 4, column 20", "5e-324 is subnormal"},
    {"number_underflow.json", "line 4, column 20", "1e-400 underflows to 0"},
    {"start_radius_tiny.json", "start.radius_m", "less than 1e-6 m"},
    {"range_min_tiny.json", "sensor.range_min_m", "less than 1e-6 m"},
    {"speed_too_small.json", "motion.speed_mps", "must be in [0.001, 1000] m/s (got 1e-05)"},
    {"name_with_nul.json", "name: ", "holds a control character"},
    {"name_with_slash.json", "name: ", "is not a file name"},
    {"key_with_newline.json", "sensor.range\\nmax_m: unknown key \"range\\nmax_m\"",
     "did you mean range_max_m?"},
    {"polygon_1001_vertices.json", "landmarks[1] (id \"L2\").polygon",
     "has 1001 vertices, more than the 1000 allowed"},
    {"name_empty.json", "name: ", "is empty"},
    {"obstacle_self_intersecting.json", "obstacles[0] (id \"bowtie\").polygon", "intersects itself"},
    {"polygon_two_vertices.json", "landmarks[1] (id \"L2\").polygon", "at least 3 vertices (got 2)"},
    {"empty_file.json", "line 1", "invalid JSON"},
    {"many_problems.json", "sensor.half_aperture_deg", "(got 0)"},
    {"target_and_targets.json", "targets: ", "has both \"target\" and \"targets\""},
    {"targets_empty.json", "targets: ", "the list is empty"},
    {"targets_not_array.json", "targets: ", "must be an array of targets (got an object)"},
    {"targets_duplicate_id.json", "targets[1] (id \"T1\").id",
     "duplicate id \"T1\" (already used by targets[0]"},
};

/// Every bad map but this one has exactly one problem (so its message is one line).
const std::string kManyProblems = "many_problems.json";

class BadMapTest : public ::testing::TestWithParam<BadMap> {};

TEST_P(BadMapTest, IsRejectedWithFileFeatureAndFix) {
  const BadMap& c = GetParam();
  const std::string path = kBadDir + c.file;
  const std::string message = error_message([&] { io::map::read_map(path); });
  // "<file>: <feature>: <what is wrong>; <how to fix>"
  EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << message;
  EXPECT_NE(message.find(c.feature), std::string::npos) << message;
  EXPECT_NE(message.find(c.what), std::string::npos) << message;
  EXPECT_NE(message.find("; ", path.size()), std::string::npos) << "no fix in: " << message;
}

INSTANTIATE_TEST_SUITE_P(Table, BadMapTest, ::testing::ValuesIn(kBadMaps),
                         [](const ::testing::TestParamInfo<BadMap>& info) {
                           std::string name = info.param.file;
                           name = name.substr(0, name.find('.'));
                           return name;
                         });

TEST(BadMaps, EveryFileHasARowAndEveryRowAFile) {
  std::set<std::string> files;
  for (const auto& entry : fs::directory_iterator(kBadDir)) files.insert(entry.path().filename());
  std::set<std::string> rows;
  for (const BadMap& c : kBadMaps) rows.insert(c.file);
  EXPECT_EQ(files, rows);
  EXPECT_GE(rows.size(), 15u);
}

TEST(BadMaps, EachHasExactlyOneProblemExceptTheMultiProblemOne) {
  for (const BadMap& c : kBadMaps) {
    if (c.file == kManyProblems) continue;
    const io::map::MapDiagnosis d = io::map::diagnose_map(kBadDir + c.file);
    EXPECT_FALSE(d.map.has_value()) << c.file;
    EXPECT_EQ(d.problems.size(), 1u) << c.file << ":\n" << ::testing::PrintToString(d.problems);
  }
}

TEST(MapReader, EveryProblemIsListedOnePerLine) {
  const std::string path = kBadDir + kManyProblems;
  const io::map::MapDiagnosis d = io::map::diagnose_map(path);
  ASSERT_FALSE(d.map.has_value());
  // In file order: half aperture 0, speed -1, duplicate id L1, a one-number target point,
  // and the typo start.pointt (once: not also "the start has no point").
  const std::vector<std::string> expected = {"sensor.half_aperture_deg: must be in (0, 180] degrees (got 0)",
                                             "motion.speed_mps: must be > 0 (got -1)",
                                             "landmarks[1] (id \"L1\").id: duplicate id \"L1\"",
                                             "target (id \"T\").point: must be a point [x, y]",
                                             "start.pointt: unknown key \"pointt\"; did you mean point?"};
  ASSERT_EQ(d.problems.size(), expected.size()) << ::testing::PrintToString(d.problems);
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(d.problems[i].rfind(path + ": ", 0), 0u) << d.problems[i];
    EXPECT_NE(d.problems[i].find(expected[i]), std::string::npos) << d.problems[i];
    EXPECT_NE(d.problems[i].find("; ", path.size()), std::string::npos) << "no fix in: " << d.problems[i];
  }
  // read_map throws one Error listing the same lines.
  const std::string message = error_message([&] { io::map::read_map(path); });
  std::string joined;
  for (const std::string& p : d.problems) joined += (joined.empty() ? "" : "\n") + p;
  EXPECT_EQ(message, joined);
}

TEST(MapReader, MissingFileNamesThePath) {
  const std::string path = kBadDir + "does_not_exist.json";
  const std::string message = error_message([&] { io::map::read_map(path); });
  EXPECT_NE(message.find(path + ": cannot open"), std::string::npos) << message;
}

TEST(MapReader, ParseMapUsesTheSourceName) {
  const std::string message = error_message([] { io::map::parse_map("{\"name\": 3}", "inline"); });
  EXPECT_EQ(message.rfind("inline: name: must be a string", 0), 0u) << message;
}

TEST(MapReader, ObstacleIdsShareTheLandmarkIdSpace) {
  const std::string text = R"({"name": "m",
    "sensor": {"range_min_m": 2, "range_max_m": 15, "half_aperture_deg": 20},
    "motion": {"heading_error_deg": 5, "speed_mps": 1, "speed_error": 0.1},
    "landmarks": [{"id": "A", "point": [0, 0]}], "target": {"id": "T", "point": [0, -10]},
    "start": {"point": [0, 10]}, "obstacles": [{"id": "A", "polygon": [[5, 5], [6, 5], [6, 6]]}]})";
  const std::string message = error_message([&] { io::map::parse_map(text, "m.json"); });
  EXPECT_NE(message.find("m.json: obstacles[0] (id \"A\").id: duplicate id"), std::string::npos) << message;
}

TEST(MapReader, UnrelatedUnknownKeyListsTheAllowedKeys) {
  const std::string text = R"({"name": "m", "zzzzzzzzzzzz": 1})";
  const std::string message = error_message([&] { io::map::parse_map(text, "m.json"); });
  EXPECT_NE(message.find("zzzzzzzzzzzz: unknown key"), std::string::npos) << message;
  EXPECT_EQ(message.find("did you mean"), std::string::npos) << message;
  EXPECT_NE(message.find("landmarks"), std::string::npos) << message;
}

// ---- good maps ---------------------------------------------------------------------------

TEST(MapReader, LonLatPositionsBecomeLocalMetresThroughTheOrigin) {
  const std::string text = R"({"name": "geo", "origin": {"lat": 24.55, "lon": -81.8},
    "sensor": {"range_min_m": 2, "range_max_m": 15, "half_aperture_deg": 20},
    "motion": {"heading_error_deg": 5, "speed_mps": 1, "speed_error": 0.1},
    "landmarks": [{"id": "W", "lonlat": [-81.7994, 24.5512]}, {"id": "P", "point": [3, 4]},
                  {"id": "A", "lonlat_polygon": [[-81.801, 24.551], [-81.800, 24.551], [-81.8005, 24.5515]]}],
    "target": {"id": "T", "lonlat": [-81.8, 24.55]},
    "start": {"lonlat": [-81.802, 24.548], "radius_m": 2},
    "obstacles": [{"id": "O", "lonlat_polygon": [[-81.803, 24.547], [-81.803, 24.5465], [-81.8025, 24.5465]]}]})";
  const Map map = io::map::parse_map(text, "geo.json");
  const io::geodesy::LocalFrame frame(*map.origin);
  const Vec2 w = frame.to_local({-81.7994, 24.5512});
  EXPECT_EQ(map.landmarks[0].shape[0].x, w.x);
  EXPECT_EQ(map.landmarks[0].shape[0].y, w.y);
  EXPECT_NEAR(w.x, 0.0006 * 111319.49 * std::cos(24.55 * M_PI / 180), 1.0);  // East, about 60.7 m
  EXPECT_NEAR(w.y, 0.0012 * 110772.0, 1.0);                                  // North, about 133 m
  EXPECT_DOUBLE_EQ(map.landmarks[1].shape[0].x, 3);
  ASSERT_EQ(map.landmarks[2].shape.size(), 3u);
  EXPECT_GT(twice_signed_area(map.landmarks[2].shape), 0);
  EXPECT_NEAR(map.target().shape[0].x, 0, 1e-9);  // the origin itself
  EXPECT_NEAR(map.target().shape[0].y, 0, 1e-9);
  EXPECT_LT(map.start.shape[0].x, 0);
  ASSERT_EQ(map.obstacles[0].polygon.size(), 3u);
  EXPECT_GT(twice_signed_area(map.obstacles[0].polygon), 0);  // given clockwise, stored CCW
}

TEST(MapReader, GoodMapWithEveryOptionalFeature) {
  const Map map = io::map::read_map(kGoodDir + "every_feature.json");
  EXPECT_EQ(map.name, "every optional feature");
  EXPECT_EQ(map.source, kGoodDir + "every_feature.json");
  ASSERT_TRUE(map.origin.has_value());
  EXPECT_DOUBLE_EQ(map.origin->lat_deg, 48.3904);
  EXPECT_DOUBLE_EQ(map.origin->lon_deg, -4.4861);
  EXPECT_DOUBLE_EQ(map.sensor.range_min_m, 1.5);
  EXPECT_DOUBLE_EQ(map.sensor.range_max_m, 20);
  EXPECT_DOUBLE_EQ(map.sensor.half_aperture_deg, 65);
  EXPECT_DOUBLE_EQ(map.motion.heading_error_deg, 3.5);
  EXPECT_DOUBLE_EQ(map.motion.speed_mps, 1.2);
  EXPECT_DOUBLE_EQ(map.motion.speed_error, 0.05);
  ASSERT_TRUE(map.motion.max_leg_length_m.has_value());
  EXPECT_DOUBLE_EQ(*map.motion.max_leg_length_m, 80);

  ASSERT_EQ(map.landmarks.size(), 3u);
  const Landmark& p1 = map.landmarks[0];
  EXPECT_EQ(p1.id, "P1");
  ASSERT_TRUE(p1.is_point());
  EXPECT_DOUBLE_EQ(p1.shape[0].x, 10.25);
  EXPECT_DOUBLE_EQ(p1.shape[0].y, -3.5);
  EXPECT_DOUBLE_EQ(p1.position_error_m, 0.75);

  // Given clockwise [[0,0],[0,4],[2,2],[4,4],[4,0]]: stored reversed, counter-clockwise.
  const Landmark& cw = map.landmarks[1];
  EXPECT_EQ(cw.id, "CW");
  const std::vector<std::pair<double, double>> expected = {{4, 0}, {4, 4}, {2, 2}, {0, 4}, {0, 0}};
  ASSERT_EQ(cw.shape.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(cw.shape[i].x, expected[i].first) << i;
    EXPECT_EQ(cw.shape[i].y, expected[i].second) << i;
  }
  EXPECT_GT(twice_signed_area(cw.shape), 0);
  EXPECT_DOUBLE_EQ(cw.position_error_m, 0);

  const Landmark& ccw = map.landmarks[2];  // already counter-clockwise: kept as given
  ASSERT_EQ(ccw.shape.size(), 4u);
  EXPECT_EQ(ccw.shape[0].x, 20);
  EXPECT_EQ(ccw.shape[1].x, 24);

  EXPECT_EQ(map.target().id, "T");
  ASSERT_EQ(map.target().shape.size(), 3u);
  EXPECT_GT(twice_signed_area(map.target().shape), 0);
  EXPECT_DOUBLE_EQ(map.target().position_error_m, 0.5);

  ASSERT_TRUE(map.start.is_point());
  EXPECT_DOUBLE_EQ(map.start.shape[0].y, 30);
  EXPECT_DOUBLE_EQ(map.start.radius_m, 2.5);

  ASSERT_EQ(map.obstacles.size(), 1u);
  EXPECT_EQ(map.obstacles[0].id, "O1");
  EXPECT_EQ(map.obstacles[0].polygon.size(), 4u);
  EXPECT_GT(twice_signed_area(map.obstacles[0].polygon), 0);

  EXPECT_EQ(&map.landmark("T"), &map.target());
  EXPECT_EQ(&map.landmark("CW"), &map.landmarks[1]);
}

TEST(MapReader, GoodMapWithPolygonStartAndDefaults) {
  const Map map = io::map::read_map(kGoodDir + "start_polygon.json");
  EXPECT_FALSE(map.origin.has_value());
  EXPECT_FALSE(map.motion.max_leg_length_m.has_value());
  EXPECT_FALSE(map.start.is_point());
  EXPECT_EQ(map.start.shape.size(), 3u);
  EXPECT_DOUBLE_EQ(map.start.radius_m, 0);
  EXPECT_TRUE(map.obstacles.empty());
  EXPECT_DOUBLE_EQ(map.landmarks[0].position_error_m, 0);
}

/// Centroid of the vertices: enough to measure spacing in a test.
Vec2 centre(const std::vector<Vec2>& shape) {
  Vec2 c;
  for (const Vec2& p : shape) {
    c.x += p.x;
    c.y += p.y;
  }
  c.x /= static_cast<double>(shape.size());
  c.y /= static_cast<double>(shape.size());
  return c;
}

TEST(DefaultMap, HasThePaperLikeScenario) {
  const Map map = io::map::read_map(kSourceDir + "/maps/default.json");
  EXPECT_DOUBLE_EQ(map.sensor.range_min_m, 2);
  EXPECT_DOUBLE_EQ(map.sensor.range_max_m, 15);
  EXPECT_DOUBLE_EQ(map.sensor.half_aperture_deg, 20);
  EXPECT_DOUBLE_EQ(map.motion.heading_error_deg, 5);
  EXPECT_DOUBLE_EQ(map.motion.speed_mps, 1);
  EXPECT_DOUBLE_EQ(map.motion.speed_error, 0.1);

  std::size_t points = 0;
  std::vector<const Landmark*> shapes;
  for (const Landmark& l : map.landmarks) {
    if (l.is_point())
      ++points;
    else
      shapes.push_back(&l);
  }
  EXPECT_GE(points, 15u);
  EXPECT_LE(points, 25u);
  ASSERT_EQ(shapes.size(), 1u);
  const std::vector<Vec2>& s = shapes[0]->shape;
  EXPECT_GE(s.size(), 10u);
  EXPECT_LE(s.size(), 16u);
  std::size_t reflex = 0;  // a counter-clockwise polygon is non-convex iff it turns right somewhere
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Vec2& a = s[i];
    const Vec2& b = s[(i + 1) % s.size()];
    const Vec2& c = s[(i + 2) % s.size()];
    if ((b.x - a.x) * (c.y - b.y) - (b.y - a.y) * (c.x - b.x) < 0) ++reflex;
  }
  EXPECT_GT(reflex, 0u);

  ASSERT_TRUE(map.landmarks.front().is_point());
  ASSERT_TRUE(map.start.is_point());
  ASSERT_TRUE(map.target().is_point());
  const Vec2 start = map.start.shape[0];
  const Vec2 target = map.target().shape[0];
  EXPECT_LT(
      std::hypot(map.landmarks.front().shape[0].x - start.x, map.landmarks.front().shape[0].y - start.y),
      map.sensor.range_max_m);
  double ymin = 1e9, ymax = -1e9, xmin = 1e9, xmax = -1e9;
  for (const Landmark& l : map.landmarks)
    for (const Vec2& p : l.shape)
      ymin = std::min(ymin, p.y), ymax = std::max(ymax, p.y), xmin = std::min(xmin, p.x),
      xmax = std::max(xmax, p.x);
  EXPECT_LT(target.y, ymin);  // target at the bottom, start at the top
  EXPECT_GT(start.y, ymax);
  EXPECT_LE(xmax - xmin, 70);
  EXPECT_GE(start.y - target.y, 100);
  EXPECT_LE(start.y - target.y, 130);

  // Not crowded: landmarks at least 8 m apart. Plan-able: a chain of hops shorter than the
  // maximum range leads from the start through landmarks to the target.
  std::vector<Vec2> nodes{start};
  for (const Landmark& l : map.landmarks) nodes.push_back(centre(l.shape));
  nodes.push_back(target);
  for (std::size_t i = 1; i < nodes.size(); ++i)
    for (std::size_t j = i + 1; j < nodes.size(); ++j)
      EXPECT_GE(std::hypot(nodes[i].x - nodes[j].x, nodes[i].y - nodes[j].y), 8) << i << " " << j;
  std::vector<bool> reached(nodes.size(), false);
  std::queue<std::size_t> todo;
  todo.push(0);
  reached[0] = true;
  while (!todo.empty()) {
    const std::size_t i = todo.front();
    todo.pop();
    for (std::size_t j = 0; j < nodes.size(); ++j)
      if (!reached[j] &&
          std::hypot(nodes[i].x - nodes[j].x, nodes[i].y - nodes[j].y) < map.sensor.range_max_m) {
        reached[j] = true;
        todo.push(j);
      }
  }
  EXPECT_TRUE(reached.back());
}

// ---- SVG -----------------------------------------------------------------------------------

/// Checks that start and end tags nest (a small well-formedness test, no XML library here).
bool tags_balanced(const std::string& svg, std::string& why) {
  std::vector<std::string> stack;
  const std::regex tag(R"(<(/?)([A-Za-z][A-Za-z0-9]*)([^>]*?)(/?)>)");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), tag); it != std::sregex_iterator(); ++it) {
    const std::smatch& m = *it;
    if (m[1] == "/") {
      if (stack.empty() || stack.back() != m[2]) {
        why = "unexpected </" + m[2].str() + ">";
        return false;
      }
      stack.pop_back();
    } else if (m[4] != "/") {
      stack.push_back(m[2]);
    }
  }
  why = stack.empty() ? "" : "unclosed <" + stack.back() + ">";
  return stack.empty();
}

TEST(Svg, WellFormedFigureWithEveryElement) {
  io::layers::SvgFigure fig(Box::corners(-10, -20, 50, 100), 600);
  fig.set_title("Default map & <plan>");
  PlainPolygon ring;
  ring.outer = {{0, 0}, {20, 0}, {20, 20}, {0, 20}};
  ring.holes = {{{5, 5}, {5, 15}, {15, 15}, {15, 5}}};
  io::layers::Style fill;
  fill.fill = "#3b7dd8";
  fill.fill_opacity = 0.3;
  fill.stroke = "#1f4e8c";
  fill.stroke_width_px = 0.8;
  fig.add_polygon_set({ring}, fill);
  fig.add_polygon({{30, 30}, {35, 30}, {32, 34}}, fill);
  io::layers::Style outline;
  outline.dash = "4 3";
  fig.add_circle({10, 50}, 15, outline);
  fig.add_polyline({{0, 0}, {10, 10}, {20, 5}}, outline);
  fig.add_arrow({0, 90}, {10, 60}, io::layers::Style{"none", "#d62728", 1.5, 1, 1, ""});
  for (io::layers::Marker m :
       {io::layers::Marker::Dot, io::layers::Marker::Square, io::layers::Marker::Triangle,
        io::layers::Marker::Diamond, io::layers::Marker::Cross})
    fig.add_marker({40, 40}, m, 7, "#2ca02c");
  fig.add_text({40, 40}, "L1 <&>");
  fig.add_scale_bar();
  fig.add_legend_entry("#2ca02c", "point landmark");
  fig.add_legend_entry(fill, "registration map (inner)");
  for (int i = 0; i < 8; ++i) fig.add_legend_entry("#888888", "a long legend entry " + std::to_string(i));

  const std::string svg = fig.to_string();
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  const std::string tail = "</svg>\n";
  ASSERT_GE(svg.size(), tail.size());
  EXPECT_EQ(svg.substr(svg.size() - tail.size()), tail);
  std::string why;
  EXPECT_TRUE(tags_balanced(svg, why)) << why;
  EXPECT_NE(svg.find("fill-rule=\"evenodd\""), std::string::npos);
  EXPECT_NE(svg.find("L1 &lt;&amp;&gt;"), std::string::npos);  // escaped
  EXPECT_EQ(svg.find("<plan>"), std::string::npos);
  EXPECT_NE(svg.find(">10 m</text>"), std::string::npos);  // round length ≤ 60 m / 4
  EXPECT_NE(svg.find("#ffffff"), std::string::npos);       // white background
  EXPECT_NE(svg.find("a long legend entry 7"), std::string::npos);
}

TEST(Svg, FlipsYAndScales) {
  io::layers::SvgFigure fig(Box::corners(0, 0, 100, 50), 532);  // 500 px of plot + 2 × 16 px margins
  EXPECT_DOUBLE_EQ(fig.scale_px_per_m(), 5.0);
  const Vec2 top_left = fig.to_pixel({0, 50});
  const Vec2 bottom_right = fig.to_pixel({100, 0});
  EXPECT_DOUBLE_EQ(top_left.x, 0);
  EXPECT_DOUBLE_EQ(top_left.y, 0);
  EXPECT_DOUBLE_EQ(bottom_right.x, 500);
  EXPECT_DOUBLE_EQ(bottom_right.y, 250);
  EXPECT_LT(fig.to_pixel({0, 40}).y, fig.to_pixel({0, 10}).y);  // North is up
  EXPECT_THROW(io::layers::SvgFigure(Box::corners(0, 0, 0, 10), 500), Error);
  EXPECT_THROW(io::layers::SvgFigure(Box::corners(0, 0, 10, 10), 10), Error);
}

TEST(Svg, DefaultMapFigure) {
  // The figure a command would draw for the default map; written to $REVISIT_IO_FIGURE when
  // set, to look at it.
  const Map map = io::map::read_map(kSourceDir + "/maps/default.json");
  io::layers::SvgFigure fig(Box::corners(-5, -5, 65, 125), 520);
  fig.set_title("maps/default.json");
  io::layers::Style ring;
  ring.stroke = "#2ca02c";
  ring.stroke_width_px = 0.6;
  ring.stroke_opacity = 0.6;
  io::layers::Style shape;
  shape.fill = "#1f77b4";
  shape.fill_opacity = 0.6;
  shape.stroke = "#1f4e8c";
  for (const Landmark& l : map.landmarks) {
    if (l.is_point()) {
      fig.add_circle(l.shape[0], map.sensor.range_max_m, ring);
      fig.add_marker(l.shape[0], io::layers::Marker::Dot, 6, "#2ca02c");
    } else {
      fig.add_polygon(l.shape, shape);
    }
    fig.add_text(centre(l.shape), l.id);
  }
  fig.add_marker(map.target().shape[0], io::layers::Marker::Dot, 8, "#d62728");
  fig.add_text(map.target().shape[0], map.target().id);
  fig.add_marker(map.start.shape[0], io::layers::Marker::Triangle, 10, "#1f77b4");
  fig.add_scale_bar();
  fig.add_legend_entry("#2ca02c", "point landmark (R_max circle)");
  fig.add_legend_entry(shape, "shape landmark");
  fig.add_legend_entry("#d62728", "target");
  fig.add_legend_entry("#1f77b4", "start");
  const std::string svg = fig.to_string();
  std::string why;
  EXPECT_TRUE(tags_balanced(svg, why)) << why;
  if (const char* out = std::getenv("REVISIT_IO_FIGURE")) std::ofstream(out) << svg;
}

}  // namespace
