// S-57 ENC cells in (io/import/chart.h, `revisit import-chart`): the real Key West cell gives the
// features of its chart exports (maps/data/keywest), the position errors come from the zones
// of confidence, and every bad cell or window is refused with exit 2 and nothing written.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <chrono>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "revisit/core/error.h"
#include "revisit/io/import/chart.h"
#include "revisit/io/map/map_reader.h"
#include "run_binary.h"

namespace {

namespace fs = std::filesystem;
using revisit::Map;
const std::string kSource = REVISIT_SOURCE_DIR;
const std::string kCell = kSource + "/tests/data/enc/US5FL4DR.000";
/// maps/keywest.json's window: its origin (the south-west corner) and the point 3 km East and
/// 3 km North of it (maps/data/keywest/README.md), in degrees.
const std::string kKeyWestWindow = "--window -81.814640 24.542070 -81.785025 24.569151";
/// The northern part of that window, without the rocks in the CATZOC 6 zone.
const std::string kNorthWindow = "--window -81.814640 24.555 -81.785025 24.569151";
const std::string kKeyWestMission =
    " --target WRECKS_02261104C63D1CCC --start-lonlat -81.814506 24.5671287 --start-radius-m 1 --name "
    "keywest";

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("revisit_chart_" + name);
  fs::remove_all(dir);
  return dir;
}

revisit::testing::RunResult import_chart(const std::string& args, const fs::path& out) {
  return revisit::testing::run_revisit("import-chart " + kCell + " " + args + " --out " + out.string());
}

std::map<std::string, const revisit::Landmark*> by_id(const Map& m) {
  std::map<std::string, const revisit::Landmark*> r;
  for (const revisit::Landmark& l : m.landmarks) r[l.id] = &l;
  r[m.target().id] = &m.target();
  return r;
}

TEST(ChartReader, ReadsTheKeyWestCellWithItsLongNames) {
  const revisit::io::import::Chart chart =
      revisit::io::import::read_s57_chart(kCell, {"WRECKS", "OBSTRN", "UWTROC"});
  std::map<std::string, int> per_class;
  const revisit::io::import::ChartFeature* wreck = nullptr;
  for (const revisit::io::import::ChartFeature& f : chart.features) {
    ++per_class[f.object_class];
    if (f.id() == "WRECKS_02261104C63D1CCC") wreck = &f;
  }
  // The cell's counts (shared/data/enc/README.md).
  EXPECT_EQ(per_class["WRECKS"], 32);
  EXPECT_EQ(per_class["OBSTRN"], 143);
  EXPECT_EQ(per_class["UWTROC"], 79);
  EXPECT_EQ(chart.zone_count, 40);
  ASSERT_NE(wreck, nullptr);
  ASSERT_EQ(wreck->geometry, revisit::io::import::ChartGeometry::Point);
  // The charted position of the keywest target, as in maps/data/keywest/landmarks.csv.
  EXPECT_EQ(wreck->rings[0][0].lon_deg, -81.813425);
  EXPECT_EQ(wreck->rings[0][0].lat_deg, 24.567648);
  ASSERT_EQ(wreck->zones.size(), 1u);
  EXPECT_EQ(wreck->zones[0].catzoc, 3);
}

TEST(ChartReader, RefusesWhatIsNoCell) {
  for (const std::string& path : {kSource + "/maps/keywest.json", kSource + "/tests/data/enc/truncated.000",
                                  kSource + "/tests/data/enc/missing.000", kSource + "/tests/data/enc"}) {
    try {
      revisit::io::import::read_s57_chart(path, {"WRECKS"});
      ADD_FAILURE() << path << " was read";
    } catch (const revisit::Error& e) {
      EXPECT_EQ(std::string(e.what()).rfind(path + ": ", 0), 0u) << e.what();
      EXPECT_NE(std::string(e.what()).find("; "), std::string::npos) << e.what();
    }
  }
}

TEST(ImportChart, TheKeyWestWindowGivesTheSixtyEightChartedPointsOfTheCsv) {
  const fs::path out = fresh_dir("keywest");
  const auto r =
      import_chart(kKeyWestWindow + kKeyWestMission + " --position-error-m 0", out / "keywest.json");
  ASSERT_EQ(r.code, 0) << r.output;
  const Map chart = revisit::io::map::read_map((out / "keywest.json").string());
  // maps/keywest.json is what import-csv makes of maps/data/keywest/landmarks.csv (test_cli).
  const Map csv = revisit::io::map::read_map(kSource + "/maps/keywest.json");
  ASSERT_TRUE(chart.origin && csv.origin);
  EXPECT_EQ(chart.origin->lat_deg, csv.origin->lat_deg);
  EXPECT_EQ(chart.origin->lon_deg, csv.origin->lon_deg);
  const auto a = by_id(chart), b = by_id(csv);
  EXPECT_EQ(a.size(), 68u);
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [id, l] : b) {
    ASSERT_TRUE(a.count(id)) << id << " is missing";
    const revisit::Landmark& c = *a.at(id);
    ASSERT_EQ(c.shape.size(), 1u) << id;
    EXPECT_LT(std::hypot(c.shape[0].x - l->shape[0].x, c.shape[0].y - l->shape[0].y), 0.01) << id;
    EXPECT_EQ(c.position_error_m, 0) << id;
  }
  EXPECT_EQ(chart.target().id, "WRECKS_02261104C63D1CCC");
  // The three obstruction areas, as obstacles, with the same outlines (the reader makes both
  // counter-clockwise; the starting vertex may differ).
  ASSERT_EQ(chart.obstacles.size(), csv.obstacles.size());
  for (const revisit::Obstacle& o : csv.obstacles) {
    const auto it = std::find_if(chart.obstacles.begin(), chart.obstacles.end(),
                                 [&](const revisit::Obstacle& c) { return c.id == o.id; });
    ASSERT_NE(it, chart.obstacles.end()) << o.id;
    ASSERT_EQ(it->polygon.size(), o.polygon.size()) << o.id;
    for (const revisit::Vec2& p : o.polygon) {
      double nearest = HUGE_VAL;
      for (const revisit::Vec2& q : it->polygon)
        nearest = std::min(nearest, std::hypot(p.x - q.x, p.y - q.y));
      EXPECT_LT(nearest, 0.01) << o.id;
    }
  }
  for (const char* needle :
       {"WRECKS: 9 points", "OBSTRN: 35 points, 3 areas", "UWTROC: 24 points", "2 lines skipped",
        "outside the window left out", "0 m for every point (--position-error-m)"})
    EXPECT_NE(r.output.find(needle), std::string::npos) << needle << "\n" << r.output;
}

TEST(ImportChart, PositionErrorsComeFromTheZonesOfConfidence) {
  const fs::path out = fresh_dir("zones");
  const auto r = import_chart(kNorthWindow + kKeyWestMission, out / "north.json");
  ASSERT_EQ(r.code, 0) << r.output;
  const Map m = revisit::io::map::read_map((out / "north.json").string());
  const auto l = by_id(m);
  EXPECT_EQ(l.size(), 42u);
  // The zone of each (read off the cell's M_QUAL polygons): C, C, A1, A1 and B.
  const std::map<std::string, double> expected = {{"WRECKS_0226241FA02A1CCC", 500},
                                                  {"WRECKS_02260BCFB2451CCC", 500},
                                                  {"OBSTRN_0226189CE9C51CCC", 5},
                                                  {"UWTROC_02262417271F1CCC", 5},
                                                  {"WRECKS_02261104C63D1CCC", 50}};
  for (const auto& [id, e] : expected) {
    ASSERT_TRUE(l.count(id)) << id;
    EXPECT_EQ(l.at(id)->position_error_m, e) << id;
  }
  std::map<double, int> histogram;
  for (const auto& [id, landmark] : l) ++histogram[landmark->position_error_m];
  EXPECT_EQ(histogram, (std::map<double, int>{{5, 5}, {50, 35}, {500, 2}}));
  EXPECT_NE(r.output.find("5 m (A1) 5 points; 50 m (B) 35 points; 500 m (C) 2 points"), std::string::npos)
      << r.output;

  // The override sets every error, the zones' included.
  const auto o =
      import_chart(kNorthWindow + kKeyWestMission + " --position-error-m 7.5", out / "override.json");
  ASSERT_EQ(o.code, 0) << o.output;
  for (const auto& [id, landmark] : by_id(revisit::io::map::read_map((out / "override.json").string())))
    EXPECT_EQ(landmark->position_error_m, 7.5) << id;
}

TEST(ImportChart, AZoneWithoutAnErrorIsRefusedUnlessOverridden) {
  const fs::path out = fresh_dir("zone_u");
  const auto r = import_chart(kKeyWestWindow + kKeyWestMission, out / "keywest.json");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_FALSE(fs::exists(out)) << "a refused import left " << out;
  // The four rocks of the CATZOC 6 (unassessed) zone, each named on its own line with the fix.
  for (const char* rock : {"UWTROC_022603AB6FC81CCC", "UWTROC_022635A63A0A1CCC", "UWTROC_02261CDE87081CCC",
                           "UWTROC_0226371A4D651CCC"})
    EXPECT_NE(
        r.output.find("US5FL4DR.000: " + std::string(rock) + ": lies in the zone of confidence M_QUAL_"),
        std::string::npos)
        << rock << "\n"
        << r.output;
  EXPECT_NE(r.output.find("CATZOC 6 (U)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("give --position-error-m"), std::string::npos) << r.output;
}

TEST(ImportChart, AreasCanBeLandmarks) {
  const fs::path out = fresh_dir("areas");
  const auto r = import_chart(kKeyWestWindow + kKeyWestMission + " --position-error-m 0 --areas-as landmarks",
                              out / "areas.json");
  ASSERT_EQ(r.code, 0) << r.output;
  const Map m = revisit::io::map::read_map((out / "areas.json").string());
  EXPECT_TRUE(m.obstacles.empty());
  int polygons = 0;
  for (const revisit::Landmark& l : m.landmarks) polygons += l.is_point() ? 0 : 1;
  EXPECT_EQ(polygons, 3);
  EXPECT_EQ(m.landmarks.size(), 67u + 3u);
}

// ---- issue 33: update files, GDAL's messages, areas across the window -----------------------

/// A copy of the Key West cell in a fresh folder, for update files beside it.
fs::path cell_copy(const std::string& name) {
  const fs::path dir = fresh_dir(name);
  fs::create_directories(dir);
  fs::copy_file(kCell, dir / "US5FL4DR.000");
  return dir;
}

std::string slurp_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const std::string kWindowArgs =
    kKeyWestWindow + " --target WRECKS_02261104C63D1CCC --start-m 0 0 --position-error-m 0";

TEST(ImportChart, UpdateFilesAreCheckedLikeTheCell) {
  // A FIFO named like an update hung import-chart (GDAL opened it); a damaged update made the
  // good .000 "not an S-57 ENC cell"; one that is no ISO 8211 file was skipped without a word.
  const fs::path dir = cell_copy("updates");
  const fs::path cell = dir / "US5FL4DR.000", update = dir / "US5FL4DR.001", out = dir / "m.json";
  const auto import = [&] {
    return revisit::testing::run_revisit("import-chart " + cell.string() + " " + kWindowArgs + " --out " +
                                         out.string());
  };
  ASSERT_EQ(::mkfifo(update.c_str(), 0600), 0);
  const auto started = std::chrono::steady_clock::now();
  auto r = import();
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(), 20);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("US5FL4DR.001: is a FIFO"), std::string::npos) << r.output;
  fs::remove(update);
  { std::ofstream(update) << "not an update at all, but long enough for a leader"; }
  r = import();
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("US5FL4DR.001: not an S-57 update file"), std::string::npos) << r.output;
  { std::ofstream(update, std::ios::binary) << slurp_file(kCell).substr(0, 3000); }  // an ISO 8211 stub
  r = import();
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("the cell opens, but not with its update files " + update.string()),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("not an S-57 ENC cell"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  fs::remove(update);
  EXPECT_EQ(import().code, 0);
  fs::remove_all(dir);
}

TEST(ImportChart, GdalMessagesAreQuotedPrintable) {
  // GDAL quotes a field tag of the cell in its message: ESC, a newline (a forged
  // "revisit: error:" line) and invalid UTF-8 passed through to the terminal.
  const fs::path dir = fresh_dir("gdal_message");
  fs::create_directories(dir);
  std::string cell = slurp_file(kCell);
  std::size_t at = 0;
  for (int k = 0; k < 4; ++k) at = cell.find("DSID", k == 0 ? 0 : at + 1);  // the 4th: a record's directory
  ASSERT_NE(at, std::string::npos);
  cell.replace(at, 4, "\x1b\n\xff!");
  { std::ofstream(dir / "evil.000", std::ios::binary) << cell; }
  const auto r = revisit::testing::run_revisit("import-chart " + (dir / "evil.000").string() +
                                               " --target W1 --start-m 0 0 --position-error-m 0 --out " +
                                               (dir / "m.json").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("Undefined field `\\x1B\\n\\xFF!'"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find('\x1b'), std::string::npos);
  EXPECT_EQ(r.output.find('\xff'), std::string::npos);
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  fs::remove_all(dir);
}

TEST(ChartReader, AnAreaCrossingTheWindowMeetsItWithoutAVertexInside) {
  // An OBSTRN area with about 361 m2 inside the window but no vertex in it was left out as
  // "outside the window".
  using revisit::io::geodesy::LonLat;
  using revisit::io::import::ring_meets_box;
  const LonLat sw{0, 0}, ne{1, 1};
  // A long thin strip through the box, its vertices far on either side.
  EXPECT_TRUE(ring_meets_box({{-5, 0.4}, {5, 0.4}, {5, 0.6}, {-5, 0.6}}, sw, ne));
  // A large area holding the whole box.
  EXPECT_TRUE(ring_meets_box({{-5, -5}, {5, -5}, {5, 5}, {-5, 5}}, sw, ne));
  // A triangle over a corner of the box, its vertices outside it.
  EXPECT_TRUE(ring_meets_box({{-1, 1.5}, {1.5, -1}, {-1, -1}}, sw, ne));
  // A vertex inside, as before.
  EXPECT_TRUE(ring_meets_box({{0.5, 0.5}, {3, 3}, {3, 0.5}}, sw, ne));
  // Truly outside: beside it, and around a corner without reaching it.
  EXPECT_FALSE(ring_meets_box({{2, 0}, {3, 0}, {3, 1}, {2, 1}}, sw, ne));
  EXPECT_FALSE(ring_meets_box({{-1, 0.9}, {-0.1, 0.9}, {-0.1, 2}, {-1, 2}}, sw, ne));
  EXPECT_FALSE(ring_meets_box({{-1, -0.5}, {0.4, -1.9}, {-1, -1.9}}, sw, ne));
}

TEST(ImportChart, AnAreaCrossingTheWindowWithoutAVertexInsideIsImported) {
  // The import end to end: this window, 2.3 km by 510 m, holds about 21 m2 of the obstruction
  // area OBSTRN_02262F3BE7671CCC and none of its vertices. Kept by its vertices only, the area
  // was left out of the map.
  const fs::path out = fresh_dir("crossing");
  const auto r = import_chart(
      "--window -81.814640 24.542070 -81.791859 24.546663 --target OBSTRN_0226009308E51CCC --start-m 0 0 "
      "--position-error-m 0",
      out / "m.json");
  ASSERT_EQ(r.code, 0) << r.output;
  const Map m = revisit::io::map::read_map((out / "m.json").string());
  EXPECT_EQ(m.target().id, "OBSTRN_0226009308E51CCC");
  const auto it = std::find_if(m.obstacles.begin(), m.obstacles.end(),
                               [](const revisit::Obstacle& o) { return o.id == "OBSTRN_02262F3BE7671CCC"; });
  ASSERT_NE(it, m.obstacles.end()) << r.output;
  // Kept whole (README: areas reaching into the window are kept whole), so not one of its
  // vertices lies in the window's [0, 2307] x [0, 510] m.
  EXPECT_GE(it->polygon.size(), 3u);
  for (const revisit::Vec2& p : it->polygon)
    EXPECT_FALSE(p.x >= 0 && p.x <= 2300 && p.y >= 0 && p.y <= 505) << p.x << " " << p.y;
  fs::remove_all(out);
}

}  // namespace
