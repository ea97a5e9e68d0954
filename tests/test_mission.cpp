// Missions out (io/mission/moos.h, `revisit export --format moos-ivp`): from a chart cell to a
// behaviour file, end to end (import-chart → plan → export). The .bhv is read back by a small
// reader of its own, its legs must be plan.json's, and the simulator flies the mission as read
// back (headings, order, durations) with zero failures, every detection within the timeout.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "revisit/io/map/map_reader.h"
#include "revisit/io/plan/plan_file.h"
#include "revisit/sim/simulate.h"
#include "run_binary.h"

namespace {

namespace fs = std::filesystem;
const std::string kSource = REVISIT_SOURCE_DIR;

std::string file_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  return b == std::string::npos ? "" : s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

/// A behaviour file as pHelmIvP reads it: `initialize VAR = VALUE` lines and
/// `Behavior = TYPE { name = value … }` blocks; `//` starts a comment.
struct BehaviourFile {
  struct Block {
    std::string type;
    std::multimap<std::string, std::string> params;
    std::string get(const std::string& key) const {
      const auto it = params.find(key);
      return it == params.end() ? "" : it->second;
    }
  };
  std::vector<std::pair<std::string, std::string>> initialize;
  std::vector<Block> blocks;
  std::vector<std::string> problems;
  std::string text;  ///< the whole file
};

std::pair<std::string, std::string> split_assignment(const std::string& line) {
  const auto eq = line.find('=');
  if (eq == std::string::npos) return {"", ""};
  return {trim(line.substr(0, eq)), trim(line.substr(eq + 1))};
}

BehaviourFile read_bhv(const std::string& text) {
  BehaviourFile f;
  f.text = text;
  std::istringstream in(text);
  BehaviourFile::Block* open = nullptr;
  bool braced = false;
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    const auto comment = line.find("//");
    if (comment != std::string::npos) line.erase(comment);
    line = trim(line);
    if (line.empty()) continue;
    const std::string where = "line " + std::to_string(number) + ": ";
    if (!open) {
      if (line.rfind("initialize", 0) == 0) {
        f.initialize.push_back(split_assignment(line.substr(10)));
      } else {
        const auto [key, value] = split_assignment(line);
        if (key != "Behavior")
          f.problems.push_back(where + "expected Behavior = TYPE or initialize, got " + line);
        f.blocks.push_back({value, {}});
        open = &f.blocks.back();
        braced = false;
      }
    } else if (!braced) {
      if (line != "{") f.problems.push_back(where + "expected {");
      braced = true;
    } else if (line == "}") {
      open = nullptr;
    } else {
      const auto [key, value] = split_assignment(line);
      if (key.empty() || value.empty()) f.problems.push_back(where + "expected name = value, got " + line);
      open->params.emplace(key, value);
    }
  }
  if (open) f.problems.push_back("a block is not closed");
  return f;
}

/// The `condition` lines of a block (pHelmIvP ANDs them).
std::set<std::string> conditions(const BehaviourFile::Block& b) {
  std::set<std::string> c;
  const auto [lo, hi] = b.params.equal_range("condition");
  for (auto it = lo; it != hi; ++it) c.insert(it->second);
  return c;
}

/// The block named `name` of `f`, or nothing.
const BehaviourFile::Block* block_named(const BehaviourFile& f, const std::string& name) {
  for (const BehaviourFile::Block& b : f.blocks)
    if (b.get("name") == name) return &b;
  return nullptr;
}

/// Every value of `key` in block `b`, in order.
std::vector<std::string> values(const BehaviourFile::Block& b, const std::string& key) {
  std::vector<std::string> v;
  const auto [lo, hi] = b.params.equal_range(key);
  for (auto it = lo; it != hi; ++it) v.push_back(it->second);
  return v;
}

struct Flown {
  double heading_deg = 0;
  double duration_s = 0;
};

class Mission : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // One folder per process: CTest runs the tests of this fixture in parallel processes.
    dir_ = fs::temp_directory_path() / ("revisit_mission_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // The README's three commands: chart cell → map → plan → mission.
    const std::string map = (dir_ / "keywest.json").string();
    import_ = revisit::testing::run_revisit(
        "import-chart " + kSource +
        "/tests/data/enc/US5FL4DR.000 --window -81.814640 24.542070 -81.785025 24.569151" +
        " --target WRECKS_02261104C63D1CCC --start-lonlat -81.814506 24.5671287 --start-radius-m 1 --name "
        "keywest" +
        " --position-error-m 0 --out " + map);
    plan_ = revisit::testing::run_revisit("plan " + map + " --out " + (dir_ / "plan").string());
    export_ =
        revisit::testing::run_revisit("export " + (dir_ / "plan" / "plan.json").string() +
                                      " --format moos-ivp --depth-m 3 --out " + (dir_ / "mission").string());
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  void SetUp() override {
    ASSERT_EQ(import_.code, 0) << import_.output;
    ASSERT_EQ(plan_.code, 0) << plan_.output;
    ASSERT_EQ(export_.code, 0) << export_.output;
  }
  static revisit::Map map() { return revisit::io::map::read_map((dir_ / "keywest.json").string()); }
  static revisit::io::plan::PlanFile plan(const revisit::Map& m) {
    return revisit::io::plan::read_plan((dir_ / "plan" / "plan.json").string(), m);
  }
  static inline fs::path dir_;
  static inline revisit::testing::RunResult import_, plan_, export_;
};

/// The legs of the mission as the helm would fly them: the heading behaviours legK_heading, in
/// the order of K (checked: each once, no gap), with their condition REVISIT_LEG = K.
std::vector<Flown> flown_legs(const BehaviourFile& f) {
  std::map<int, Flown> by_leg;
  for (const BehaviourFile::Block& b : f.blocks) {
    const std::string name = b.get("name");
    if (b.type != "BHV_ConstantHeading" || name.rfind("leg", 0) != 0) continue;
    const int k = std::stoi(name.substr(3));
    EXPECT_EQ(name, "leg" + std::to_string(k) + "_heading");
    EXPECT_EQ(by_leg.count(k), 0u) << "two heading behaviours for leg " << k;
    EXPECT_EQ(conditions(b).count("REVISIT_LEG = " + std::to_string(k)), 1u) << name;
    by_leg[k] = {std::stod(b.get("heading")), std::stod(b.get("duration"))};
  }
  std::vector<Flown> legs;
  for (const auto& [k, l] : by_leg) {
    EXPECT_EQ(k, static_cast<int>(legs.size()) + 1) << "legs are not numbered 1, 2, …";
    legs.push_back(l);
  }
  return legs;
}

TEST_F(Mission, TheBehaviourFileHoldsThePlansLegs) {
  const revisit::Map m = map();
  const revisit::io::plan::PlanFile p = plan(m);
  ASSERT_TRUE(p.found);
  const BehaviourFile f = read_bhv(file_text(dir_ / "mission" / "keywest.bhv"));
  EXPECT_TRUE(f.problems.empty()) << ::testing::PrintToString(f.problems);
  // Strings stay strings and the leg a number (the MOOSDB fixes a variable's type at its first
  // write and refuses the other type later).
  const std::vector<std::pair<std::string, std::string>> init{{"REVISIT_PHASE", "dive"},
                                                              {"REVISIT_LEG", "1"},
                                                              {"REVISIT_ABORT", "none"},
                                                              {"SONAR_DETECTION", "none"},
                                                              {"REVISIT_WINDOW", "0"}};
  EXPECT_EQ(f.initialize, init);

  const std::vector<Flown> legs = flown_legs(f);
  ASSERT_EQ(legs.size(), p.legs.size());
  for (std::size_t i = 0; i < legs.size(); ++i) {
    EXPECT_EQ(legs[i].heading_deg, p.legs[i].heading_deg) << "leg " << i + 1;  // the domain holds it
    EXPECT_EQ(legs[i].duration_s, p.legs[i].duration_s[1]) << "leg " << i + 1;
  }
  std::set<std::string> names;
  for (const BehaviourFile::Block& b : f.blocks) {
    const std::string name = b.get("name");
    const auto c = conditions(b);
    // Every behaviour has a duration (the default 0 kills ConstantSpeed/ConstantDepth at once).
    EXPECT_FALSE(b.get("duration").empty()) << name;
    // The abort is latched: every behaviour but the abort's own needs REVISIT_ABORT = none.
    if (name.rfind("abort_", 0) == 0)
      EXPECT_EQ(c.count("REVISIT_ABORT != none"), 1u) << name;
    else
      EXPECT_EQ(c.count("REVISIT_ABORT = none"), 1u) << name;
    // A timed behaviour's clock runs only while it runs, and its end is an abort, or the opening
    // of its leg's detection window (no recoveries in this plan).
    if (b.get("duration") != "no-time-limit") {
      EXPECT_EQ(b.get("duration_idle_decay"), "false") << name;
      const bool window = name.find("_window") != std::string::npos;
      EXPECT_EQ(b.get("endflag").rfind(window ? "REVISIT_WINDOW = " : "REVISIT_ABORT = ", 0), 0u) << name;
    }
    if (b.type == "BHV_ConstantHeading") EXPECT_EQ(b.get("peakwidth"), "0") << name;
    if (b.type == "BHV_ConstantDepth")
      EXPECT_EQ(std::stod(b.get("depth")),
                name.rfind("abort_", 0) == 0 || name.rfind("arrived_", 0) == 0 ? 0.0 : 3.0)
          << name;
    names.insert(name);
  }
  // pHelmIvP refuses a behaviour whose name is a prefix of another's.
  for (const std::string& a : names)
    for (const std::string& b : names)
      if (a != b) EXPECT_NE(b.rfind(a, 0), 0u) << a << " is a prefix of " << b;
  // Each relocation's marker is the departure point in the helm's grid (MOOSGeodesy's UTM around
  // the map's origin): distances are the plan's times the UTM scale (about 0.9996 here), and
  // directions turned by the meridian convergence (grid north is 0.338 deg west of true north at
  // Key West, so grid azimuths are 0.338 deg larger; MOOSGeodesy agrees, tests/moos), so a frame
  // left in local metres, or turned the wrong way, fails.
  std::vector<std::pair<revisit::Vec2, revisit::Vec2>> points;  // (plan, helm)
  for (std::size_t i = 1; i < p.legs.size(); ++i) {
    ASSERT_TRUE(p.legs[i].relocation) << i;
    const BehaviourFile::Block* marker = nullptr;
    for (const BehaviourFile::Block& b : f.blocks)
      if (b.get("name") == "approach" + std::to_string(i + 1) + "_marker") marker = &b;
    ASSERT_NE(marker, nullptr) << "leg " << i + 1;
    // The departure point, as the relocation's comment gives it in the helm's grid.
    const std::string tag = "//----- relocate to leg " + std::to_string(i + 1) + " ";
    const std::size_t at = f.text.find(tag);
    ASSERT_NE(at, std::string::npos) << tag;
    const std::size_t from = f.text.find("departure point ", at) + 16;
    const std::string xy = f.text.substr(from, f.text.find(' ', from) - from);
    const revisit::Vec2 helm{std::stod(xy.substr(0, xy.find(','))), std::stod(xy.substr(xy.find(',') + 1))};
    // The approach's line is crossed a little before it (the helm's latency), on the leg's line,
    // by a quarter of the clearance at most.
    const std::string mxy = marker->get("points");
    const revisit::Vec2 mark{std::stod(mxy.substr(0, mxy.find(','))),
                             std::stod(mxy.substr(mxy.find(',') + 1))};
    const double early = std::hypot(helm.x - mark.x, helm.y - mark.y);
    EXPECT_GT(early, 0) << "leg " << i + 1;
    EXPECT_LE(early, p.legs[i].relocation->clearance_m / 4 + 1e-9) << "leg " << i + 1;
    const double h =
        std::stod(block_named(f, "leg" + std::to_string(i + 1) + "_heading")->get("heading")) * M_PI / 180;
    EXPECT_NEAR((helm.x - mark.x) * std::sin(h) + (helm.y - mark.y) * std::cos(h), early, 1e-3)
        << "leg " << i + 1;
    EXPECT_EQ(marker->get("capture_line"), "true");
    // The approach ends on the crossing; its radius (and the slip radius, which must not exceed
    // it) may end it early along the leg by a tenth of the clearance at most: the rest is the
    // navigator's.
    const double radius = std::stod(marker->get("capture_radius"));
    EXPECT_LE(radius, p.legs[i].relocation->clearance_m / 10 * (1 + 1e-9));
    EXPECT_LE(std::stod(marker->get("slip_radius")), radius);
    points.push_back({p.legs[i].relocation->point, helm});
  }
  for (std::size_t a = 0; a < points.size(); ++a)
    for (std::size_t b = a + 1; b < points.size(); ++b) {
      const revisit::Vec2 d0{points[b].first.x - points[a].first.x, points[b].first.y - points[a].first.y};
      const revisit::Vec2 d1{points[b].second.x - points[a].second.x,
                             points[b].second.y - points[a].second.y};
      if (std::hypot(d0.x, d0.y) < 5) continue;
      EXPECT_NEAR(std::hypot(d1.x, d1.y) / std::hypot(d0.x, d0.y), 0.9996, 2e-4) << a << " " << b;
      const double turn =
          std::remainder(std::atan2(d1.x, d1.y) - std::atan2(d0.x, d0.y), 2 * M_PI) * 180 / M_PI;
      EXPECT_NEAR(turn, 0.338, 0.01) << a << " " << b;
    }
  // The header tells the vehicle's integrator what to post and the frame of the headings.
  const std::string text = file_text(dir_ / "mission" / "keywest.bhv");
  for (const char* needle :
       {"SONAR_DETECTION = \"range=R,bearing=B\"", "TRUE North", "declination", "UTM zone 17N"})
    EXPECT_NE(text.find(needle), std::string::npos) << needle;
  // The operator's contract: the helm's domain lines (depth included), one table row per leg,
  // the fix, α's budget, the aborts and the restart.
  const std::string sheet = file_text(dir_ / "mission" / "mission.md");
  for (std::size_t i = 0; i < p.legs.size(); ++i) {
    const std::string row = "| " + std::to_string(i + 1) + " | " +
                            revisit::io::plan::node_name(m, p.legs[i].from) + " | " +
                            revisit::io::plan::node_name(m, p.legs[i].to) + " | ";
    EXPECT_NE(sheet.find(row), std::string::npos) << row << "\n" << sheet;
  }
  for (const char* needle :
       {"domain = course:0:359.5:720", "domain = depth:0:6.0:201", "MOOS_MANUAL_OVERRIDE = false",
        "from_landmark", "compass error **plus** the heading-control error", "## Aborts", "legK_timeout",
        "## Restart", "LatOrigin = 24.54207"})
    EXPECT_NE(sheet.find(needle), std::string::npos) << needle << "\n" << sheet;
}

TEST_F(Mission, TheSimulatorFliesTheMissionAsReadBackWithoutFailure) {
  const revisit::Map m = map();
  const revisit::io::plan::PlanFile p = plan(m);
  const std::vector<Flown> legs = flown_legs(read_bhv(file_text(dir_ / "mission" / "keywest.bhv")));
  ASSERT_EQ(legs.size(), p.legs.size());
  // The plan's departure sets, the mission's headings in the mission's order.
  revisit::io::plan::PlanFile flown = p;
  for (std::size_t i = 0; i < legs.size(); ++i) flown.legs[i].heading_deg = legs[i].heading_deg;
  revisit::sim::SimOptions options;
  options.samples = 600;
  options.seed = 13;
  const revisit::sim::SimReport report = revisit::sim::simulate(m, flown, options);
  EXPECT_EQ(report.failures(), 0);
  ASSERT_EQ(report.legs.size(), legs.size());
  const double slowest = m.motion.speed_mps * (1 - m.motion.speed_error);
  for (std::size_t i = 0; i < legs.size(); ++i) {
    EXPECT_GT(report.legs[i].trajectories, 0) << "leg " << i + 1;
    // The latest detection at the slowest speed fires before the timeout.
    EXPECT_LE(report.legs[i].max_detection_m / slowest, legs[i].duration_s) << "leg " << i + 1;
  }
  // The check has teeth: the same mission with the headings of two legs swapped fails.
  revisit::io::plan::PlanFile swapped = flown;
  std::swap(swapped.legs[1].heading_deg, swapped.legs[2].heading_deg);
  EXPECT_GT(revisit::sim::simulate(m, swapped, options).failures(), 0);
}

// Issue 33: a map whose places moved is not the map planned on, whichever place moved (a leg
// from the start alone, the target, an obstacle): export refuses it by the plan's fingerprint.
TEST_F(Mission, AMapWithMovedPlacesIsRefused) {
  const nlohmann::json original = nlohmann::json::parse(file_text(dir_ / "keywest.json"));
  ASSERT_TRUE(original.contains("obstacles") && !original["obstacles"].empty());
  const auto moved = [&](const std::string& what, nlohmann::json map) {
    const fs::path path = dir_ / ("moved-" + what + ".json");
    std::ofstream(path) << map.dump(2);
    return revisit::testing::run_revisit("export " + (dir_ / "plan" / "plan.json").string() + " --map " +
                                         path.string() + " --format moos-ivp --out " +
                                         (dir_ / ("moved-" + what)).string());
  };
  // The untouched map, written the same way, exports.
  EXPECT_EQ(moved("none", original).code, 0);
  const auto shift = [](nlohmann::json& point) { point[0] = point[0].get<double>() + 1e-5; };
  // A map names a place in WGS-84 (lonlat, lonlat_polygon) or in local metres (point, polygon).
  const auto place = [](nlohmann::json& o, std::initializer_list<const char*> keys) -> nlohmann::json& {
    for (const char* k : keys)
      if (o.contains(k)) return o[k];
    ADD_FAILURE() << "none of the keys in " << o.dump();
    return o;
  };
  nlohmann::json target = original;
  shift(place(target["target"], {"lonlat", "point"}));
  nlohmann::json obstacle = original;
  for (nlohmann::json& p : place(obstacle["obstacles"][0], {"lonlat_polygon", "polygon"})) shift(p);
  for (const auto& [what, map] : {std::pair{"target", target}, std::pair{"obstacle", obstacle}}) {
    const auto r = moved(what, map);
    EXPECT_EQ(r.code, 2) << what << ": " << r.output;
    EXPECT_NE(r.output.find("map.fingerprint"), std::string::npos) << what << ": " << r.output;
    EXPECT_FALSE(fs::exists(dir_ / ("moved-" + std::string(what)) / "keywest.bhv")) << what;
  }
}

TEST_F(Mission, AnotherSpeedRescalesTheTimeouts) {
  const revisit::Map m = map();
  const revisit::io::plan::PlanFile p = plan(m);
  const fs::path out = dir_ / "slow";
  const auto r = revisit::testing::run_revisit("export " + (dir_ / "plan" / "plan.json").string() +
                                               " --format moos-ivp --speed-mps 0.5 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const std::vector<Flown> legs = flown_legs(read_bhv(file_text(out / "keywest.bhv")));
  ASSERT_EQ(legs.size(), p.legs.size());
  for (std::size_t i = 0; i < legs.size(); ++i) {
    EXPECT_GE(legs[i].duration_s, p.legs[i].distance_m[1] / (0.5 * (1 - m.motion.speed_error))) << i;
    EXPECT_LT(legs[i].duration_s, p.legs[i].distance_m[1] / (0.5 * (1 - m.motion.speed_error)) + 0.002) << i;
  }
}

TEST_F(Mission, APlanForACurrentTimesOutAtTheSlowestGroundSpeedAndSaysSo) {
  // Real water (#27): plan.json's durations are over the ground; the export checks them in
  // the plan's current, writes them as the timeouts, and mission.md names the current.
  const revisit::Map m = map();
  const fs::path planned = dir_ / "wet-plan", out = dir_ / "wet";
  const auto p = revisit::testing::run_revisit("plan " + (dir_ / "keywest.json").string() +
                                               " --current-mps 0.05 --quiet --out " + planned.string());
  ASSERT_EQ(p.code, 0) << p.output;
  const revisit::io::plan::PlanFile wet = revisit::io::plan::read_plan((planned / "plan.json").string(), m);
  EXPECT_EQ(wet.parameters.current_mps, 0.05);
  const auto r = revisit::testing::run_revisit("export " + (planned / "plan.json").string() +
                                               " --format moos-ivp --depth-m 3 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const std::vector<Flown> legs = flown_legs(read_bhv(file_text(out / "keywest.bhv")));
  ASSERT_EQ(legs.size(), wet.legs.size());
  const double slowest_ground = m.motion.speed_mps * (1 - m.motion.speed_error) - 0.05;
  for (std::size_t i = 0; i < legs.size(); ++i) {
    EXPECT_GE(legs[i].duration_s, wet.legs[i].distance_m[1] / slowest_ground) << i;
    EXPECT_LT(legs[i].duration_s, wet.legs[i].distance_m[1] / slowest_ground + 0.002) << i;
  }
  EXPECT_NE(file_text(out / "mission.md").find("current of up to 0.05 m/s"), std::string::npos);
  // Still-water durations in a plan that says 0.05 m/s are refused (exit 2), not flown.
  std::string text = file_text(planned / "plan.json");
  const std::size_t at = text.find("\"current_mps\": 0.05");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, std::string("\"current_mps\": 0.05").size(), "\"current_mps\": 0.0");
  {
    std::ofstream f(planned / "plan.json", std::ios::trunc);
    f << text;
  }
  const auto refused = revisit::testing::run_revisit("export " + (planned / "plan.json").string() +
                                                     " --format moos-ivp --out " + (dir_ / "wet2").string());
  EXPECT_EQ(refused.code, 2) << refused.output;
  EXPECT_NE(refused.output.find("duration_s"), std::string::npos) << refused.output;
}

// Issue 28, item 3 in the helm: a detection before a leg's earliest time to detection is
// certainly not its goal. The window opens at duration_s[0] (leg 1's from the dive's start),
// the goal is taken only inside it, and a detection before it aborts.
TEST_F(Mission, EachLegTakesItsGoalOnlyInsideItsDetectionWindow) {
  const revisit::io::plan::PlanFile p = plan(map());
  const BehaviourFile f = read_bhv(file_text(dir_ / "mission" / "keywest.bhv"));
  int windows = 0;
  for (std::size_t i = 0; i < p.legs.size(); ++i) {
    const std::string k = std::to_string(i + 1);
    const BehaviourFile::Block* detected = block_named(f, "leg" + k + "_detected");
    ASSERT_NE(detected, nullptr) << "leg " << k;
    const BehaviourFile::Block* window = block_named(f, "leg" + k + "_window");
    const BehaviourFile::Block* early = block_named(f, "leg" + k + "_early");
    if (p.legs[i].duration_s[0] == 0) {  // the goal may be in view at once: no window
      EXPECT_EQ(window, nullptr) << "leg " << k;
      EXPECT_EQ(conditions(*detected).count("REVISIT_WINDOW = " + k), 0u) << "leg " << k;
      continue;
    }
    ++windows;
    ASSERT_NE(window, nullptr) << "leg " << k;
    ASSERT_NE(early, nullptr) << "leg " << k;
    EXPECT_EQ(std::stod(window->get("duration")), p.legs[i].duration_s[0]) << "leg " << k;
    EXPECT_EQ(window->get("endflag"), "REVISIT_WINDOW = " + k);
    // Leg 1's window counts from the dive's start, the others' from the leg's start.
    EXPECT_EQ(conditions(*window).count("REVISIT_PHASE = leg"), i == 0 ? 0u : 1u) << "leg " << k;
    EXPECT_EQ(conditions(*detected).count("REVISIT_WINDOW = " + k), 1u) << "leg " << k;
    const std::set<std::string> c = conditions(*early);
    EXPECT_EQ(c.count("SONAR_DETECTION != none"), 1u);
    EXPECT_EQ(c.count("REVISIT_WINDOW != " + k), 1u);
    EXPECT_EQ(early->get("runflag"), "REVISIT_ABORT = leg" + k + "_early_detection");
  }
  EXPECT_GT(windows, 0) << "no leg of the plan has a window: the test checks nothing";
  const std::string sheet = file_text(dir_ / "mission" / "mission.md");
  EXPECT_NE(sheet.find("legK_early_detection"), std::string::npos) << sheet;
  EXPECT_NE(sheet.find("never before"), std::string::npos) << sheet;
}

/// Exports `plan` (written to DIR/NAME.json) with the default map; the .bhv, mission.md and the
/// plan as read.
struct Exported {
  revisit::testing::RunResult run;
  BehaviourFile bhv;
  std::string sheet;
  revisit::io::plan::PlanFile plan;
};
Exported export_default(const fs::path& dir, const std::string& name, const nlohmann::json& plan) {
  const std::string map = kSource + "/maps/default.json";
  fs::create_directories(dir);
  std::ofstream(dir / (name + ".json")) << plan.dump(1);
  Exported e;
  e.run = revisit::testing::run_revisit("export " + (dir / (name + ".json")).string() + " --map " + map +
                                        " --format moos-ivp --out " + (dir / name).string());
  if (e.run.code != 0) return e;
  e.bhv = read_bhv(file_text(dir / name / "default.bhv"));
  e.sheet = file_text(dir / name / "mission.md");
  e.plan = revisit::io::plan::read_plan((dir / (name + ".json")).string(), revisit::io::map::read_map(map));
  return e;
}

// Issue 28, item 6: a leg's recovery is flown after its timeout, as legs numbered on from the
// plan's: the turn onto its first heading (for the plan's recovery_turn_m at the fastest speed),
// then its legs, the last one arriving or relocating to the leg where the plan resumes. Leg 1's
// is not flown (its timeout counts from depth, after a dive the plan does not bound), nor any
// when the plan allows no turn; mission.md says which and why.
// tests/data/mission/recovery-plan.json: `revisit plan ../../../maps/default.json --miss-robust
// --recovery --recovery-turn-m 1` (legs 1, 2 and 4 have a recovery to the target).
TEST(MissionExport, RecoveriesAreFlownAfterTheirLegsTimeouts) {
  const fs::path dir = fs::temp_directory_path() / ("revisit_mission_recovery_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const nlohmann::json stored =
      nlohmann::json::parse(file_text(fs::path(kSource) / "tests/data/mission/recovery-plan.json"));
  // The recovery of leg 2 cut where it meets the plan again: it resumes at that leg.
  nlohmann::json resuming = stored;
  nlohmann::json& cut = resuming["legs"][1]["recovery"];
  std::size_t meets = 0, resume_leg = 0;
  for (std::size_t i = 0; i < cut["legs"].size() && resume_leg == 0; ++i)
    for (std::size_t j = 2; j < resuming["legs"].size() && resume_leg == 0; ++j)
      if (resuming["legs"][j]["from"] == cut["legs"][i]["to"]) meets = i, resume_leg = j + 1;
  ASSERT_GT(resume_leg, 0u) << "leg 2's recovery never meets the plan again";
  cut["legs"].erase(cut["legs"].begin() + static_cast<long>(meets) + 1, cut["legs"].end());
  cut["resumes_at"] = cut["legs"].back()["to"];
  for (const bool resumes : {false, true}) {
    const Exported e = export_default(dir, resumes ? "resuming" : "stored", resumes ? resuming : stored);
    ASSERT_EQ(e.run.code, 0) << e.run.output;
    EXPECT_TRUE(e.bhv.problems.empty()) << ::testing::PrintToString(e.bhv.problems);
    const revisit::io::plan::PlanFile& p = e.plan;
    ASSERT_EQ(p.parameters.recovery_turn_m, 1);
    const revisit::Map m = revisit::io::map::read_map(kSource + "/maps/default.json");
    const double fast = m.motion.speed_mps * (1 + m.motion.speed_error);
    int next = static_cast<int>(p.legs.size()) + 1, flown = 0;
    for (std::size_t i = 0; i < p.legs.size(); ++i) {
      const revisit::io::plan::PlanLeg& leg = p.legs[i];
      const std::string k = std::to_string(i + 1);
      const BehaviourFile::Block* heading = block_named(e.bhv, "leg" + k + "_heading");
      ASSERT_NE(heading, nullptr);
      const std::vector<std::string> ends = values(*heading, "endflag");
      if (leg.recovery.empty() || i == 0) {
        EXPECT_EQ(ends, std::vector<std::string>{"REVISIT_ABORT = leg" + k + "_timeout"}) << "leg " << k;
        continue;
      }
      ++flown;
      const std::string r = std::to_string(next);
      EXPECT_EQ(ends, (std::vector<std::string>{"REVISIT_LEG = " + r, "REVISIT_PHASE = turn"}))
          << "leg " << k;
      const BehaviourFile::Block* turn = block_named(e.bhv, "turn" + r + "_time");
      ASSERT_NE(turn, nullptr) << "leg " << k;
      // The helm flies a timed turn for at least two iterations more than its timer (0.5 s at
      // AppTick 4: the turn starts an iteration after the timeout, and ends at the first
      // iteration past its time); with them, it must stay within the plan's 1 m.
      EXPECT_GT(std::stod(turn->get("duration")), 0);
      EXPECT_LE((std::stod(turn->get("duration")) + 0.5) * fast, 1.0)
          << "the turn may go farther than the plan allows";
      // The detector is reset as the recovery starts (the turn swept its beam), after the
      // mission's own reset of SONAR_DETECTION, so that what it posts then is read on this leg.
      EXPECT_EQ(
          values(*turn, "endflag"),
          (std::vector<std::string>{"SONAR_DETECTION = none", "SONAR_RESET = " + r, "REVISIT_PHASE = leg"}));
      ASSERT_NE(block_named(e.bhv, "turn" + r + "_heading"), nullptr);
      EXPECT_EQ(std::stod(block_named(e.bhv, "turn" + r + "_heading")->get("heading")),
                leg.recovery[0].heading_deg);
      // The recovery's legs, numbered on; each after the first with its relocation.
      for (std::size_t j = 0; j < leg.recovery.size(); ++j, ++next) {
        const std::string n = std::to_string(next);
        const BehaviourFile::Block* h = block_named(e.bhv, "leg" + n + "_heading");
        ASSERT_NE(h, nullptr) << "recovery leg " << n;
        EXPECT_EQ(std::stod(h->get("heading")), leg.recovery[j].heading_deg);
        EXPECT_EQ(std::stod(h->get("duration")), leg.recovery[j].duration_s[1]);
        EXPECT_EQ(block_named(e.bhv, "approach" + n + "_marker") != nullptr, j > 0) << "recovery leg " << n;
      }
      const std::vector<std::string> last =
          values(*block_named(e.bhv, "leg" + std::to_string(next - 1) + "_detected"), "runflag");
      if (resumes && i == 1)
        EXPECT_EQ(last, (std::vector<std::string>{"REVISIT_LEG = " + std::to_string(resume_leg),
                                                  "REVISIT_PHASE = relocate"}));
      else
        EXPECT_EQ(last, std::vector<std::string>{"REVISIT_PHASE = arrived"});
      EXPECT_NE(e.sheet.find("- leg " + k + "'s timeout: turn for"), std::string::npos) << e.sheet;
    }
    EXPECT_GT(flown, 0);
    EXPECT_EQ(block_named(e.bhv, "leg" + std::to_string(next) + "_heading"), nullptr)
        << "more legs than recoveries";
    EXPECT_NE(e.sheet.find("## Recoveries"), std::string::npos);
    EXPECT_NE(e.sheet.find("Not flown (the leg's timeout aborts): leg 1"), std::string::npos) << e.sheet;
    if (resumes)
      EXPECT_NE(
          e.sheet.find("where the plan resumes with the relocation to leg " + std::to_string(resume_leg)),
          std::string::npos)
          << e.sheet;
  }
  // With no turn allowed, no recovery is flown, and mission.md says why.
  nlohmann::json flat = stored;
  flat["parameters"].erase("recovery_turn_m");
  const Exported e = export_default(dir, "flat", flat);
  ASSERT_EQ(e.run.code, 0) << e.run.output;
  EXPECT_EQ(file_text(dir / "flat" / "default.bhv").find("REVISIT_PHASE = turn"), std::string::npos);
  EXPECT_NE(e.sheet.find("plan --recovery-turn-m is 0"), std::string::npos) << e.sheet;
  // Nor with a turn shorter than the helm's latency.
  nlohmann::json short_turn = stored;
  short_turn["parameters"]["recovery_turn_m"] = 0.5;
  const Exported s = export_default(dir, "short", short_turn);
  ASSERT_EQ(s.run.code, 0) << s.run.output;
  EXPECT_EQ(file_text(dir / "short" / "default.bhv").find("REVISIT_PHASE = turn"), std::string::npos);
  EXPECT_NE(s.sheet.find("less than the helm's latency"), std::string::npos) << s.sheet;
  fs::remove_all(dir);
}

TEST(MissionExport, ANoPlanFileExitsOneAndWritesNothing) {
  const fs::path out = fs::temp_directory_path() / ("revisit_mission_no_plan_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const auto r = revisit::testing::run_revisit(
      "export " + kSource + "/tests/data/mission/no_plan.json --format moos-ivp --out " + out.string());
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("no_plan.json: status: no_plan (start reaches no landmark)"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(MissionExport, ANoPlanOrRefusedPlanRemovesAnEarlierMissionFromTheFolder) {
  // An operator must not fly the mission an earlier export left where this one failed.
  const fs::path out = fs::temp_directory_path() / ("revisit_mission_stale_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string good = "export " + kSource + "/tests/data/mission/plan.json --format moos-ivp --out ";
  ASSERT_EQ(revisit::testing::run_revisit(good + out.string()).code, 0);
  ASSERT_TRUE(fs::exists(out / "keywest.bhv") && fs::exists(out / "mission.md"));
  { std::ofstream(out / "notes.txt") << "the operator's own file"; }
  const auto none = revisit::testing::run_revisit(
      "export " + kSource + "/tests/data/mission/no_plan.json --format moos-ivp --out " + out.string());
  EXPECT_EQ(none.code, 1) << none.output;
  EXPECT_FALSE(fs::exists(out / "keywest.bhv"));
  EXPECT_FALSE(fs::exists(out / "mission.md"));
  EXPECT_TRUE(fs::exists(out / "notes.txt")) << "a file of another name was touched";
  // The same after a refused plan (exit 2).
  ASSERT_EQ(revisit::testing::run_revisit(good + out.string()).code, 0);
  const auto refused =
      revisit::testing::run_revisit("export " + kSource + "/tests/data/mission/plan.json --format moos-ivp " +
                                    "--speed-mps 1e308 --out " + out.string());
  EXPECT_EQ(refused.code, 2) << refused.output;
  EXPECT_FALSE(fs::exists(out / "keywest.bhv"));
  EXPECT_FALSE(fs::exists(out / "mission.md"));
  fs::remove_all(out);
}

TEST(MissionExport, TheMapIsFoundBesideThePlan) {
  // tests/data/mission/plan.json names ../../../maps/keywest.json, relative to itself.
  const fs::path out = fs::temp_directory_path() / ("revisit_mission_beside_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const auto r = revisit::testing::run_revisit(
      "export " + kSource + "/tests/data/mission/plan.json --format moos-ivp --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(out / "keywest.bhv"));
  EXPECT_TRUE(fs::exists(out / "mission.md"));
}

TEST(MissionExport, APlanWithoutDeparturePointsIsRefused) {
  // A plan.json of a revisit before relocations: legs after the first have no departure_point.
  const fs::path out = fs::temp_directory_path() / ("revisit_mission_no_dep_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const auto r = revisit::testing::run_revisit(
      "export " + kSource + "/tests/data/mission/no-departure-points.json --format moos-ivp --out " +
      out.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("no-departure-points.json: legs[1].departure_point: missing"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("plan again"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace

namespace {

TEST_F(Mission, MethodTwoTimeoutsAllowForTheTurnOnTheSpot) {
  const revisit::Map m = map();
  const fs::path plan2 = dir_ / "plan2";
  const auto p = revisit::testing::run_revisit("plan " + (dir_ / "keywest.json").string() +
                                               " --method 2 --out " + plan2.string());
  ASSERT_EQ(p.code, 0) << p.output;
  const revisit::io::plan::PlanFile plan = revisit::io::plan::read_plan((plan2 / "plan.json").string(), m);
  ASSERT_EQ(plan.method, 2);
  const auto r =
      revisit::testing::run_revisit("export " + (plan2 / "plan.json").string() +
                                    " --format moos-ivp --turn-s 12.5 --out " + (dir_ / "mission2").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string text = file_text(dir_ / "mission2" / "keywest.bhv");
  EXPECT_NE(text.find("method 2 (stop at the departure landmark, turn on the spot)"), std::string::npos);
  const std::vector<Flown> legs = flown_legs(read_bhv(text));
  ASSERT_EQ(legs.size(), plan.legs.size());
  // The first leg starts at the start point (no turn); every other one has the turn's time.
  for (std::size_t i = 0; i < legs.size(); ++i)
    EXPECT_NEAR(legs[i].duration_s, plan.legs[i].duration_s[1] + (i == 0 ? 0 : 12.5), 5e-4)
        << "leg " << i + 1;
}

}  // namespace

namespace {

// Issue 33, the exporter's items: the values of plan.json it turns into timeouts and capture
// radii are checked against the map (as the planner writes them), its flags are bounded like a
// map's fields, and what it copies into comments and Markdown is escaped.
class ExportInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("revisit_export_input_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ifstream in(kSource + "/tests/data/mission/plan.json");
    plan_ = nlohmann::json::parse(in);
  }
  void TearDown() override { fs::remove_all(dir_); }
  /// `revisit export` of `plan` (written to `name` in the scratch folder) with the Key West map.
  revisit::testing::RunResult export_plan(const nlohmann::json& plan, const std::string& flags = "",
                                          const std::string& name = "plan.json") {
    std::ofstream(dir_ / name) << plan.dump(2);
    return revisit::testing::run_revisit("export '" + (dir_ / name).string() + "' --map " + kSource +
                                         "/maps/keywest.json --format moos-ivp " + flags + " --out " + out());
  }
  std::string out() const { return (dir_ / "mission").string(); }
  fs::path dir_;
  nlohmann::json plan_;
};

TEST_F(ExportInput, ThePlansValuesAreCheckedAgainstTheMap) {
  ASSERT_EQ(export_plan(plan_).code, 0);  // the untampered plan exports
  fs::remove_all(out());
  struct Case {
    const char* what;
    const char* key;
    nlohmann::json value;
    const char* needle;
  };
  const std::vector<Case> cases{
      // A 35 m leg's timeout of 1e30 s, and 1e308 written as a 63-digit number.
      {"a timeout of 1e30 s",
       "duration_s",
       {7.232, 1e30},
       "legs[1].duration_s: [7.232, 1e+30] s is not distance_m"},
      {"a timeout of 1e308 s", "duration_s", {7.232, 1e308}, "legs[1].duration_s"},
      {"a timeout shorter than the distance at the slowest speed",
       "duration_s",
       {7.232, 30},
       "expected [7.232, 37.982]"},
      {"negative distances",
       "distance_m",
       {-5, -10},
       "legs[1].distance_m: [-5.0, -10.0] is not 0 <= min <= max"},
      {"inverted distances", "distance_m", {34.183, 7.956}, "legs[1].distance_m"},
      {"a distance of 1e30 m", "distance_m", {7.956, 1e30}, "four times the extent of map"},
      {"a clearance of 1e30 m", "clearance_m", 1e30,
       "legs[1].clearance_m: 1e+30 m is more than the sonar's range"},
  };
  for (const Case& c : cases) {
    nlohmann::json p = plan_;
    p["legs"][1][c.key] = c.value;
    const auto r = export_plan(p);
    EXPECT_EQ(r.code, 2) << c.what << "\n" << r.output;
    EXPECT_NE(r.output.find("plan.json: legs[1]."), std::string::npos) << c.what << "\n" << r.output;
    EXPECT_NE(r.output.find(c.needle), std::string::npos) << c.what << "\n" << r.output;
    EXPECT_NE(r.output.find("give the plan.json that `revisit plan` wrote for this map"), std::string::npos)
        << c.what << "\n"
        << r.output;
    EXPECT_FALSE(fs::exists(out())) << c.what;
  }
}

TEST_F(ExportInput, FlagsAreBoundedLikeTheMapsFields) {
  const std::vector<std::pair<std::string, std::string>> cases{
      {"--speed-mps 1e308", "in [0.001, 1000], got 1e+308"},   // every timeout was 0.001 s
      {"--speed-mps 5e-324", "in [0.001, 1000], got 5e-324"},  // wrote duration = inf
      {"--speed-mps 0.0005", "in [0.001, 1000]"},
      {"--depth-m 1e308", "in [0, 11000], got 1e+308"},
      {"--lead-in-m 1e9", "in (0, 10000], got 1000000000"},
      {"--lead-in-m 0", "in (0, 10000], got 0"},
      {"--turn-s 1e12", "in [0, 86400]"},
      {"--dive-timeout-s 1e12", "in [0, 86400]"},
  };
  for (const auto& [flag, needle] : cases) {
    const auto r = export_plan(plan_, flag);
    EXPECT_EQ(r.code, 2) << flag << "\n" << r.output;
    EXPECT_NE(r.output.find(needle), std::string::npos) << flag << "\n" << r.output;
    // The message names the flag as it is typed.
    EXPECT_NE(r.output.find("revisit: error: " + flag.substr(0, flag.find(' ')) + ": must be "),
              std::string::npos)
        << flag << "\n"
        << r.output;
    EXPECT_FALSE(fs::exists(out())) << flag;
  }
  // The bounds themselves are accepted.
  EXPECT_EQ(export_plan(plan_, "--speed-mps 1000 --depth-m 11000").code, 0);
}

TEST_F(ExportInput, APathWithNewlinesStaysInItsComment) {
  // Issue 33: a plan path containing newlines landed raw in the .bhv header, so a
  // `Behavior = BHV_Waypoint {…}` block in the path became a live behaviour.
  const std::string name = "p\nBehavior = BHV_Waypoint\n{\n  name = evil\n  points = 0,0\n}\n.json";
  const auto good = export_plan(plan_);
  ASSERT_EQ(good.code, 0) << good.output;
  const std::string clean = file_text(dir_ / "mission" / "keywest.bhv");
  fs::remove_all(out());
  const auto r = export_plan(plan_, "", name);
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string text = file_text(dir_ / "mission" / "keywest.bhv");
  const auto count = [](const std::string& t, const std::string& what) {
    std::size_t n = 0;
    for (std::size_t at = t.find(what); at != std::string::npos; at = t.find(what, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count(text, "\nBehavior = "), count(clean, "\nBehavior = "));
  EXPECT_NE(text.find("\\n  name = evil"), std::string::npos);  // escaped, inside the comment
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);)
    if (line.find("evil") != std::string::npos) {
      EXPECT_EQ(line.rfind("//", 0), 0u) << line;
    }
  const std::string sheet = file_text(dir_ / "mission" / "mission.md");
  EXPECT_EQ(sheet.find("\n  name = evil"), std::string::npos);
}

TEST_F(ExportInput, IdsWithPipesAndHtmlAreEscapedInMissionMd) {
  // Issue 33: ids with `|` or HTML landed raw in mission.md's table.
  const std::string from = "OBSTRN_0226267F3B821CCC", id = "A|B<img src=x onerror=alert(1)>&_*";
  std::ifstream in(kSource + "/maps/keywest.json");
  nlohmann::json map = nlohmann::json::parse(in);
  for (auto& l : map["landmarks"])
    if (l["id"] == from) l["id"] = id;
  std::ofstream(dir_ / "keywest.json") << map.dump(2);
  nlohmann::json plan = plan_;
  for (auto& l : plan["legs"]) {
    if (l["from"] == from) l["from"] = id;
    if (l["to"] == from) l["to"] = id;
  }
  std::ofstream(dir_ / "plan.json") << plan.dump(2);
  const auto r =
      revisit::testing::run_revisit("export " + (dir_ / "plan.json").string() + " --map " +
                                    (dir_ / "keywest.json").string() + " --format moos-ivp --out " + out());
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string sheet = file_text(dir_ / "mission" / "mission.md");
  EXPECT_EQ(sheet.find("<img"), std::string::npos) << sheet;
  EXPECT_NE(sheet.find("A\\|B&lt;img src=x onerror=alert(1)&gt;&amp;\\_\\*"), std::string::npos) << sheet;
  // Every row of the legs table has as many cell separators (unescaped `|`) as its header.
  const auto cells = [](const std::string& row) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < row.size(); ++i)
      if (row[i] == '|' && (i == 0 || row[i - 1] != '\\')) ++n;
    return n;
  };
  std::istringstream lines(sheet);
  std::size_t header = 0, rows = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("| leg |", 0) == 0)
      header = cells(line);
    else if (header && line.rfind("| ", 0) == 0) {
      EXPECT_EQ(cells(line), header) << line;
      ++rows;
    }
  }
  EXPECT_EQ(rows, plan["legs"].size());
  // The .bhv has the id in its comments only, as it is (no control characters to escape).
  const std::string bhv = file_text(dir_ / "mission" / "keywest.bhv");
  std::istringstream bl(bhv);
  for (std::string line; std::getline(bl, line);)
    if (line.find("A|B") != std::string::npos) {
      EXPECT_EQ(line.rfind("//", 0), 0u) << line;
    }
}

}  // namespace
