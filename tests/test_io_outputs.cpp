// Tests of the io module's writers and files: atomic outputs, GeoJSON (local and RFC 7946),
// geo-referencing, plan.json written and read back, the importers' map text.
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

using revisit::testing::error_message;
using revisit::testing::twice_signed_area;

// ---- atomic outputs ----------------------------------------------------------------------

class OutputDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("revisit_test_io_" + std::to_string(::getpid()) + "_" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  static std::vector<std::string> listing(const fs::path& dir) {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename());
    std::sort(names.begin(), names.end());
    return names;
  }
  static std::string contents(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

  fs::path root_;
};

TEST_F(OutputDirTest, NothingIsLeftWhenNotCommitted) {
  const fs::path out = root_ / "a" / "b";
  {
    io::files::OutputDir dir(out.string());
    EXPECT_TRUE(fs::is_directory(out));
    dir.write("plan.json", "{}");
    dir.write("figure.svg", "<svg/>");
    EXPECT_EQ(dir.pending(), (std::vector<std::string>{"plan.json", "figure.svg"}));
    EXPECT_FALSE(fs::exists(out / "plan.json"));  // not before commit
  }
  EXPECT_FALSE(fs::exists(root_ / "a"));  // the folders it created are gone too
  EXPECT_TRUE(listing(root_).empty());
}

TEST_F(OutputDirTest, ExistingFolderAndFilesAreUntouchedWhenNotCommitted) {
  { std::ofstream(root_ / "plan.json") << "old"; }
  {
    io::files::OutputDir dir(root_.string());
    dir.write("plan.json", "new");
    dir.write("other.json", "x");
  }
  EXPECT_EQ(listing(root_), (std::vector<std::string>{"plan.json"}));
  EXPECT_EQ(contents(root_ / "plan.json"), "old");
}

TEST_F(OutputDirTest, CommitLeavesExactlyTheFiles) {
  const fs::path out = root_ / "out";
  {
    io::files::OutputDir dir(out.string() + "/");
    dir.write("plan.json", "first");
    dir.write("plan.json", "{\"status\": \"found\"}");  // rewritten: the last content wins
    dir.write("layers.local.geojson", std::string(100000, 'x'));
    dir.commit();
    EXPECT_TRUE(dir.pending().empty());
    EXPECT_EQ(dir.final_path("plan.json"), out / "plan.json");
  }
  EXPECT_EQ(listing(out), (std::vector<std::string>{"layers.local.geojson", "plan.json"}));
  EXPECT_EQ(contents(out / "plan.json"), "{\"status\": \"found\"}");
  EXPECT_EQ(contents(out / "layers.local.geojson").size(), 100000u);
}

TEST_F(OutputDirTest, SigtermWhileWritingLeavesNoTemporaryAndNoNewFolder) {
  // A SIGTERM during the writing left `.simulate.svg.tmp-PID-1` and the new folders.
  const fs::path out = root_ / "new" / "run";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    io::files::OutputDir dir(out.string(), {"simulate.svg"});
    dir.write("simulate.svg", std::string(1000, 'x'));
    ::raise(SIGTERM);
    ::_exit(0);  // not reached: the handler ends the process with the signal
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << status;
  EXPECT_FALSE(fs::exists(root_ / "new"));
  EXPECT_TRUE(listing(root_).empty());
}

TEST_F(OutputDirTest, AFailedRunRemovesTheEarlierOutputsOfItsCommand) {
  { std::ofstream(root_ / "plan.json") << "old"; }
  { std::ofstream(root_ / "notes.txt") << "mine"; }
  {
    io::files::OutputDir dir(root_.string(), {"plan.json", "plan.svg"});
    dir.write("plan.json", "new");
  }                                                                    // not committed: failed
  EXPECT_EQ(listing(root_), (std::vector<std::string>{"notes.txt"}));  // other files untouched
}

TEST_F(OutputDirTest, CommitRemovesEarlierOutputsItDidNotRewrite) {
  { std::ofstream(root_ / "plan.json") << "old"; }
  { std::ofstream(root_ / "plan.html") << "old"; }  // an earlier run with --html
  {
    io::files::OutputDir dir(root_.string(), {"plan.json", "plan.html"});
    dir.write("plan.json", "new");
    dir.commit();
  }
  EXPECT_EQ(listing(root_), (std::vector<std::string>{"plan.json"}));
  EXPECT_EQ(contents(root_ / "plan.json"), "new");
}

TEST_F(OutputDirTest, UncreatableFolderIsNamedInTheError) {
  { std::ofstream(root_ / "file") << "x"; }
  const std::string bad = (root_ / "file" / "sub").string();
  const std::string message = error_message([&] { io::files::OutputDir dir(bad); });
  EXPECT_NE(message.find(bad), std::string::npos) << message;
  EXPECT_NE(message.find("cannot create"), std::string::npos) << message;
}

TEST_F(OutputDirTest, NamesWithFoldersAreRefused) {
  io::files::OutputDir dir(root_.string());
  EXPECT_THROW(dir.write("../escape.json", "x"), Error);
  EXPECT_THROW(dir.write("", "x"), Error);
  EXPECT_FALSE(fs::exists(root_.parent_path() / "escape.json"));
}

// ---- GeoJSON -------------------------------------------------------------------------------

TEST(GeoJson, ParsesBackWithClosedOrientedRingsFrameAndProperties) {
  io::layers::FeatureCollection fc;
  fc.set_name("layers");
  fc.set_origin(GeoOrigin{48.39, -4.49});
  PlainPolygon square;
  square.outer = {{0, 0}, {0, 10}, {10, 10}, {10, 0}};  // clockwise on purpose
  square.holes = {{{2, 2}, {8, 2}, {8, 8}, {2, 8}}};    // counter-clockwise on purpose
  PlainPolygon tiny;
  tiny.outer = {{20, 0}, {20.1, 0}, {20, 0.1 + 0.2}};  // 0.30000000000000004
  fc.add_polygon_set({square, tiny}, {{"layer", "regmap"},
                                      {"side", "inner"},
                                      {"landmark_id", "L4"},
                                      {"heading_deg", 45.5},
                                      {"cell_deg", 2.5},
                                      {"count", std::size_t{3}}});
  fc.add_point({1.5, -2}, {{"layer", "landmark"}, {"label", "L<1>&\"x\""}});
  fc.add_line({{0, 0}, {3, 4}, {6, 0}}, {{"layer", "leg"}, {"from", "L1"}, {"to", "L2"}});
  fc.add_polygon_set({}, {{"layer", "backf"}, {"bad", std::nan("")}});
  EXPECT_EQ(fc.size(), 4u);

  const nlohmann::json j = nlohmann::json::parse(fc.to_string());
  EXPECT_EQ(j["type"], "FeatureCollection");
  EXPECT_EQ(j["name"], "layers");
  EXPECT_EQ(j["revisit:frame"], "local-enu-metres");
  EXPECT_DOUBLE_EQ(j["revisit:origin"]["lat"].get<double>(), 48.39);
  EXPECT_DOUBLE_EQ(j["revisit:origin"]["lon"].get<double>(), -4.49);
  ASSERT_EQ(j["features"].size(), 4u);

  const nlohmann::json& f0 = j["features"][0];
  EXPECT_EQ(f0["type"], "Feature");
  EXPECT_EQ(f0["geometry"]["type"], "MultiPolygon");
  EXPECT_EQ(f0["properties"]["layer"], "regmap");
  EXPECT_EQ(f0["properties"]["side"], "inner");
  EXPECT_EQ(f0["properties"]["landmark_id"], "L4");
  EXPECT_DOUBLE_EQ(f0["properties"]["heading_deg"].get<double>(), 45.5);
  EXPECT_DOUBLE_EQ(f0["properties"]["cell_deg"].get<double>(), 2.5);
  EXPECT_TRUE(f0["properties"]["count"].is_number_integer());
  EXPECT_EQ(f0["properties"]["count"], 3);
  const nlohmann::json& polygons = f0["geometry"]["coordinates"];
  ASSERT_EQ(polygons.size(), 2u);
  ASSERT_EQ(polygons[0].size(), 2u);  // exterior + one hole
  for (const auto& polygon : polygons)
    for (std::size_t r = 0; r < polygon.size(); ++r) {
      const nlohmann::json& ring = polygon[r];
      ASSERT_GE(ring.size(), 4u);
      EXPECT_EQ(ring.front(), ring.back()) << "ring not closed";
      std::vector<Vec2> open;
      for (std::size_t i = 0; i + 1 < ring.size(); ++i)
        open.push_back({ring[i][0].get<double>(), ring[i][1].get<double>()});
      if (r == 0)
        EXPECT_GT(twice_signed_area(open), 0) << "exterior must be counter-clockwise";
      else
        EXPECT_LT(twice_signed_area(open), 0) << "hole must be clockwise";
    }
  // Coordinates read back to the very same doubles.
  bool found = false;
  for (const auto& v : polygons[1][0]) found = found || v[1].get<double>() == 0.1 + 0.2;
  EXPECT_TRUE(found);

  const nlohmann::json& f1 = j["features"][1];
  EXPECT_EQ(f1["geometry"]["type"], "Point");
  EXPECT_EQ(f1["geometry"]["coordinates"], nlohmann::json::array({1.5, -2.0}));
  EXPECT_EQ(f1["properties"]["label"], "L<1>&\"x\"");

  const nlohmann::json& f2 = j["features"][2];
  EXPECT_EQ(f2["geometry"]["type"], "LineString");
  EXPECT_EQ(f2["geometry"]["coordinates"].size(), 3u);
  EXPECT_EQ(f2["properties"]["from"], "L1");
  EXPECT_EQ(f2["properties"]["to"], "L2");

  const nlohmann::json& f3 = j["features"][3];
  EXPECT_TRUE(f3["geometry"]["coordinates"].empty());
  EXPECT_TRUE(f3["properties"]["bad"].is_null());  // NaN has no JSON literal
}

TEST(GeoJson, NoOriginMemberWithoutOriginAndBadInputThrows) {
  io::layers::FeatureCollection fc;
  const nlohmann::json j = nlohmann::json::parse(fc.to_string());
  EXPECT_FALSE(j.contains("revisit:origin"));
  EXPECT_EQ(j["revisit:frame"], "local-enu-metres");
  EXPECT_TRUE(j["features"].empty());
  EXPECT_THROW(fc.add_line({{0, 0}}, {}), Error);
  EXPECT_THROW(fc.add_point({std::nan(""), 0}, {}), Error);
  EXPECT_THROW(fc.add_polygon_set({PlainPolygon{{{0, 0}, {1, 1}}, {}}}, {}), Error);
}

// ---- geo-referencing ----------------------------------------------------------------------

TEST(Geo, RoundTripLocalToWgs84ToLocalWithinOneMillimetreOver5Km) {
  const io::geodesy::LocalFrame frame(GeoOrigin{24.542070, -81.814640});
  std::mt19937_64 random(20240607);
  std::uniform_real_distribution<double> radius(0, 5000), angle(-M_PI, M_PI);
  double worst = 0;
  for (int i = 0; i < 20000; ++i) {
    const double r = radius(random), a = angle(random);
    const Vec2 p{r * std::cos(a), r * std::sin(a)};
    const io::geodesy::LonLat g = frame.to_wgs84(p);
    const Vec2 back = frame.to_local(g);
    worst = std::max(worst, std::hypot(back.x - p.x, back.y - p.y));
  }
  EXPECT_LT(worst, 1e-3);
  EXPECT_LT(worst, 1e-6) << "the Newton step should reach micrometres";
}

TEST(Geo, RoundTripHoldsAtHighLatitudeAndAcrossTheAntimeridian) {
  for (const GeoOrigin& origin : {GeoOrigin{78.2, 15.6}, GeoOrigin{-65.0, 179.99}, GeoOrigin{0, 0}}) {
    const io::geodesy::LocalFrame frame(origin);
    std::mt19937_64 random(7);
    std::uniform_real_distribution<double> coordinate(-5000, 5000);
    for (int i = 0; i < 2000; ++i) {
      const Vec2 p{coordinate(random), coordinate(random)};
      const io::geodesy::LonLat g = frame.to_wgs84(p);
      EXPECT_GE(g.lon_deg, -180);
      EXPECT_LE(g.lon_deg, 180);
      const Vec2 back = frame.to_local(g);
      ASSERT_LT(std::hypot(back.x - p.x, back.y - p.y), 1e-3) << origin.lat_deg << " " << p.x << " " << p.y;
    }
  }
}

TEST(Geo, OneArcMinuteAtTheEquatorHasItsKnownLength) {
  // WGS-84: one minute of latitude at the equator is 1842.90 m of meridian, one minute of
  // longitude 1855.32 m of equator (the tangent plane differs by micrometres at this range).
  const io::geodesy::LocalFrame frame(GeoOrigin{0, 0});
  const Vec2 north = frame.to_local({0, 1.0 / 60});
  const Vec2 east = frame.to_local({1.0 / 60, 0});
  EXPECT_NEAR(north.y, 1842.90, 0.01);
  EXPECT_NEAR(north.x, 0, 1e-9);
  EXPECT_NEAR(east.x, 1855.32, 0.01);
  EXPECT_NEAR(east.y, 0, 1e-9);
}

TEST(Geo, BadPositionsAndFarPointsThrow) {
  EXPECT_THROW(io::geodesy::LocalFrame(GeoOrigin{91, 0}), Error);
  EXPECT_THROW(io::geodesy::LocalFrame(GeoOrigin{0, std::nan("")}), Error);
  const io::geodesy::LocalFrame frame(GeoOrigin{24.5, -81.8});
  EXPECT_THROW(frame.to_local({-81.8, 95}), Error);
  EXPECT_THROW(frame.to_local({100, 24.5}), Error);  // the far side of the Earth
  EXPECT_THROW(frame.to_wgs84({2e6, 0}), Error);
  EXPECT_THROW(frame.to_wgs84({std::nan(""), 0}), Error);
}

/// Polygon with a hole (both given with the "wrong" winding), a point and a line, in metres.
io::layers::FeatureCollection sample_layers() {
  io::layers::FeatureCollection fc;
  fc.set_name("sample");
  PlainPolygon square;
  square.outer = {{0, 0}, {0, 4000}, {4000, 4000}, {4000, 0}};                // clockwise on purpose
  square.holes = {{{1000, 1000}, {3000, 1000}, {3000, 3000}, {1000, 3000}}};  // CCW on purpose
  PlainPolygon sliver;  // thin: orientation must survive the projection
  sliver.outer = {{-2000, -2000}, {-1000, -2000}, {-1000, -1999.999}};
  fc.add_polygon_set({square, sliver}, {{"layer", "regmap"}, {"side", "inner"}});
  fc.add_point({-3000, 2500}, {{"layer", "landmark"}, {"landmark_id", "W1"}});
  fc.add_line({{0, 0}, {-4500, 1000}}, {{"layer", "leg"}});
  return fc;
}

std::string file_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(GeoJson, Rfc7946LayerIsValidAndMapsBackToTheLocalLayer) {
  const fs::path dir = fs::temp_directory_path() / ("revisit_test_geo_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const GeoOrigin origin{24.542070, -81.814640};
  const io::layers::FeatureCollection fc = sample_layers();
  {
    io::files::OutputDir out(dir.string());
    const std::vector<std::string> names = io::layers::write_layers(out, "layers", fc, origin);
    EXPECT_EQ(names, (std::vector<std::string>{"layers.local.geojson", "layers.geojson"}));
    out.commit();
  }
  const std::string geo = file_text(dir / "layers.geojson");
  const std::string local = file_text(dir / "layers.local.geojson");
  EXPECT_EQ(local, fc.to_string());
  const std::vector<std::string> problems = rfc7946::problems(geo);
  EXPECT_TRUE(problems.empty()) << ::testing::PrintToString(problems);
  // The checker is not blind: the local layer breaks it (its frame member; metres as degrees).
  EXPECT_FALSE(rfc7946::problems(local).empty());

  // Same features, same properties, positions that map back to the local ones within 1 mm.
  const nlohmann::json g = nlohmann::json::parse(geo), l = nlohmann::json::parse(local);
  EXPECT_EQ(g["name"], "sample");
  ASSERT_EQ(g["features"].size(), l["features"].size());
  const io::geodesy::LocalFrame frame(origin);
  std::size_t compared = 0;
  std::function<void(const nlohmann::json&, const nlohmann::json&)> compare = [&](const nlohmann::json& a,
                                                                                  const nlohmann::json& b) {
    ASSERT_EQ(a.size(), b.size());
    if (a.size() == 2 && a[0].is_number()) {  // a position
      const Vec2 back = frame.to_local({a[0].get<double>(), a[1].get<double>()});
      EXPECT_LT(std::hypot(back.x - b[0].get<double>(), back.y - b[1].get<double>()), 1e-3);
      ++compared;
      return;
    }
    for (std::size_t i = 0; i < a.size(); ++i) compare(a[i], b[i]);
  };
  for (std::size_t i = 0; i < g["features"].size(); ++i) {
    EXPECT_EQ(g["features"][i]["properties"], l["features"][i]["properties"]);
    EXPECT_EQ(g["features"][i]["geometry"]["type"], l["features"][i]["geometry"]["type"]);
    compare(g["features"][i]["geometry"]["coordinates"], l["features"][i]["geometry"]["coordinates"]);
  }
  EXPECT_EQ(compared, 5u + 5u + 4u + 1u + 2u);
  fs::remove_all(dir);
}

TEST(GeoJson, WithoutAnOriginOnlyTheLocalLayerIsWritten) {
  const fs::path dir = fs::temp_directory_path() / ("revisit_test_geo_local_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  {
    io::files::OutputDir out(dir.string());
    EXPECT_EQ(io::layers::write_layers(out, "x", sample_layers(), std::nullopt),
              std::vector<std::string>{"x.local.geojson"});
    out.commit();
  }
  EXPECT_TRUE(fs::exists(dir / "x.local.geojson"));
  EXPECT_FALSE(fs::exists(dir / "x.geojson"));
  fs::remove_all(dir);
}

TEST(GeoJson, Rfc7946CheckerCatchesBrokenFiles) {
  const auto with = [](const std::string& geometry) {
    return R"({"type": "FeatureCollection", "features": [{"type": "Feature", "properties": {}, "geometry": )" +
           geometry + "}]}";
  };
  EXPECT_TRUE(
      rfc7946::problems(with(R"({"type": "Polygon", "coordinates": [[[0,0],[1,0],[1,1],[0,0]]]})")).empty());
  for (const std::string& bad :
       {with(R"({"type": "Polygon", "coordinates": [[[0,0],[1,0],[1,1],[0,1]]]})"),     // not closed
        with(R"({"type": "Polygon", "coordinates": [[[0,0],[1,1],[1,0],[0,0]]]})"),     // clockwise
        with(R"({"type": "Polygon", "coordinates": [[[0,0],[1,0],[0,0]]]})"),           // 3 positions
        with(R"({"type": "Polygon", "coordinates": [[[0,0],[4,0],[4,4],[0,0]],
                                                       [[1,1],[3,1],[3,2],[1,1]]]})"),  // CCW hole
        with(R"({"type": "Point", "coordinates": [200, 10]})"),                         // lon range
        with(R"({"type": "Point", "coordinates": [10, -91]})"),                         // lat range
        with(R"({"type": "LineString", "coordinates": [[0, 0]]})"),                     // 1 position
        with(R"({"type": "Circle", "coordinates": [0, 0]})"),                           // no such type
        with(R"({"type": "Point", "coordinates": [0, 0], "properties": {}})"),          // foreign in geometry
        std::string(R"({"type": "FeatureCollection", "crs": {}, "features": []})"),
        std::string(R"({"type": "FeatureCollection", "revisit:frame": "local-enu-metres", "features": []})"),
        std::string(R"({"type": "FeatureCollection", "features": [{"type": "Feature", "geometry": null}]})")})
    EXPECT_FALSE(rfc7946::problems(bad).empty()) << bad;
}

TEST(GeoJson, AntimeridianCrossingIsRefused) {
  io::layers::FeatureCollection fc;
  fc.add_line({{-2000, 0}, {2000, 0}}, {{"layer", "leg"}});
  EXPECT_THROW(fc.to_rfc7946(GeoOrigin{0, 180}), Error);
  EXPECT_NO_THROW(fc.to_rfc7946(GeoOrigin{0, 179}));
}

// ---- plan.json -----------------------------------------------------------------------------

TEST(PlanFile, WritesBackTheFileItRead) {
  // A plan.json written by `revisit plan`: read into plain values and written again, byte for
  // byte (the writer and the reader agree on every field).
  const std::string path = kSourceDir + "/tests/data/plans/default.plan.json";
  const Map map = io::map::read_map(kSourceDir + "/maps/default.json");
  const std::string text = io::files::read_user_file(path, "plan file", io::files::kMaxPlanBytes);
  const io::plan::PlanFile plan = io::plan::parse_plan(text, path, map);
  EXPECT_EQ(io::plan::plan_json(plan, map), text);
  const io::plan::PlanFile again = io::plan::parse_plan(io::plan::plan_json(plan, map), "again", map);
  ASSERT_EQ(again.legs.size(), plan.legs.size());
  EXPECT_EQ(again.parameters.k, plan.parameters.k);
  EXPECT_EQ(again.parameters.memory_mb, plan.parameters.memory_mb);
  EXPECT_EQ(again.cost_m, plan.cost_m);
  EXPECT_EQ(again.evaluated_edges, plan.evaluated_edges);
}

TEST(PlanFile, WritesANoPlanWithItsReasonAndANullCost) {
  const Map map = io::map::read_map(kSourceDir + "/maps/default.json");
  io::plan::PlanFile plan;
  plan.reason = "the target is never detected";
  plan.cost_m = HUGE_VAL;
  plan.map_file = "maps/default.json";
  const std::string text = io::plan::plan_json(plan, map);
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_EQ(j.at("status"), "no_plan");
  EXPECT_EQ(j.at("reason"), plan.reason);
  EXPECT_TRUE(j.at("cost_m").is_null());
  EXPECT_FALSE(j.contains("tour"));
  const io::plan::PlanFile back = io::plan::parse_plan(text, "plan.json", map);
  EXPECT_FALSE(back.found);
  EXPECT_EQ(back.reason, plan.reason);
  EXPECT_EQ(back.cost_m, HUGE_VAL);
}

// ---- importers -----------------------------------------------------------------------------

TEST(Import, MapTextIsAValidMap) {
  const std::vector<io::import::Charted> points =
      io::import::parse_csv_points("lon,lat,id\n-81.8,24.55,W1\n-81.801,24.551,T\n", "p.csv");
  io::import::ImportedMap m;
  m.name = "mine";
  m.origin = {24.5, -81.9};
  m.start_m = Vec2{0, 0};
  m.sensor = {2, 15, 20};
  m.motion = {5, 1, 0.1, std::nullopt};
  const std::string text = io::import::imported_map_text(m, points[1], {points[0]}, {});
  const Map map = io::map::parse_map(text, "m.json");
  EXPECT_EQ(map.name, "mine");
  ASSERT_EQ(map.landmarks.size(), 1u);
  EXPECT_EQ(map.landmarks[0].id, "W1");
  EXPECT_EQ(map.target().id, "T");
  EXPECT_NE(text.find("\n  \"target\": {\"id\":\"T\""), std::string::npos) << text;
}

TEST(Import, GeoJsonAreasBecomeOpenRings) {
  const std::string text =
      R"({"type": "FeatureCollection", "features": [{"type": "Feature", "properties": {"name": "reef"},
          "geometry": {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1], [0, 0]]]}}]})";
  const std::vector<io::import::Charted> areas = io::import::parse_geojson_areas(text, "a.geojson");
  ASSERT_EQ(areas.size(), 1u);
  EXPECT_EQ(areas[0].id, "reef");
  EXPECT_EQ(areas[0].shape.size(), 3u);  // the closing position is dropped
  EXPECT_THROW(io::import::parse_geojson_areas("[]", "a.geojson"), Error);
}

}  // namespace
