// The revisit executable end to end: exit codes, messages, files written atomically.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "run_binary.h"

#include "rfc7946_check.h"

namespace {

namespace fs = std::filesystem;
const std::string kSource = REVISIT_SOURCE_DIR;

using Result = revisit::testing::RunResult;
Result run(const std::string& args) { return revisit::testing::run_revisit(args); }

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("revisit_cli_" + name);
  fs::remove_all(dir);
  return dir;
}

TEST(Cli, RegmapOnTheDefaultMapWritesBothFilesAndPrintsAreas) {
  const fs::path out = fresh_dir("regmap");
  const Result r =
      run("regmap " + kSource + "/maps/default.json --landmark S1 --heading-deg 30 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("P_in"), std::string::npos);
  EXPECT_NE(r.output.find("P_out"), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "regmap.local.geojson"));
  EXPECT_TRUE(fs::exists(out / "regmap.svg"));
  std::ifstream in(out / "regmap.local.geojson");
  std::stringstream text;
  text << in.rdbuf();
  for (const char* needle :
       {"\"layer\":\"regmap\"", "\"side\":\"inner\"", "\"side\":\"outer\"", "\"landmark_id\":\"S1\"",
        "\"heading_deg\":30", "\"cell_deg\":2.5", "revisit:frame"})
    EXPECT_NE(text.str().find(needle), std::string::npos) << needle;
}

TEST(Cli, BackprojectWritesTheLayers) {
  const fs::path out = fresh_dir("backproject");
  const Result r = run("backproject " + kSource +
                       "/maps/default.json --to L2 --from L1 --heading-deg 148.75 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("BACKF"), std::string::npos);
  std::ifstream in(out / "backproject.local.geojson");
  std::stringstream text;
  text << in.rdbuf();
  for (const char* needle :
       {"\"layer\":\"back\"", "\"layer\":\"wback\"", "\"layer\":\"backf\"", "\"layer\":\"departure\""})
    EXPECT_NE(text.str().find(needle), std::string::npos) << needle;
  EXPECT_TRUE(fs::exists(out / "backproject.svg"));
}

TEST(Cli, EveryBadMapExitsTwoNamingTheFileAndLeavesNothing) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(kSource + "/tests/data/bad")) {
    const fs::path out = fresh_dir("bad");
    const Result r =
        run("regmap " + entry.path().string() + " --landmark L1 --heading-deg 0 --out " + out.string());
    EXPECT_EQ(r.code, 2) << entry.path() << "\n" << r.output;
    EXPECT_NE(r.output.find(entry.path().filename().string()), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out)) << entry.path();
    ++count;
  }
  EXPECT_GE(count, 15);
}

TEST(Cli, BadArgumentsExitTwo) {
  const std::string map = kSource + "/maps/default.json";
  const fs::path out = fresh_dir("args");
  for (const std::string& args :
       {"regmap " + map + " --landmark NOPE --heading-deg 0 --out " + out.string(),
        "regmap " + map + " --landmark L1 --heading-deg 0 --cell-deg 7 --out " + out.string(),
        "regmap " + map + " --landmark L1 --heading-deg 0 --tol-m -1 --out " + out.string(),
        "regmap " + map + " --landmark L1 --out " + out.string(),
        "backproject " + map + " --to L2 --from L2 --heading-deg 0 --out " + out.string(),
        "backproject " + map + " --to L2 --heading-deg 0 --method 3 --out " + out.string(),
        "frobnicate " + map, std::string("regmap /nonexistent/map.json --landmark L1 --heading-deg 0")}) {
    const Result r = run(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.output;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
  EXPECT_NE(run("regmap " + map + " --landmark NOPE --heading-deg 0").output.find("L1"), std::string::npos);
}

TEST(Cli, UnwritableOutputFolderExitsTwo) {
  const Result r =
      run("regmap " + kSource + "/maps/default.json --landmark L1 --heading-deg 0 --out /proc/revisit");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("/proc/revisit"), std::string::npos) << r.output;
}

std::string file_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// The command that made maps/keywest.json (also in maps/README.md).
std::string keywest_import(const std::string& out) {
  const std::string data = kSource + "/maps/data/keywest";
  return "import-csv " + data + "/landmarks.csv --areas " + data + "/obstruction_areas.geojson" +
         " --name keywest --origin-lat 24.542070 --origin-lon -81.814640" +
         " --target WRECKS_02261104C63D1CCC --start-lonlat -81.814506 24.5671287 --start-radius-m 1 --out " +
         out;
}

TEST(Cli, ImportCsvReproducesTheKeyWestMapAndValidateDescribesIt) {
  const fs::path out = fresh_dir("import");
  const Result r = run(keywest_import((out / "keywest.json").string()));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(file_text(out / "keywest.json"), file_text(kSource + "/maps/keywest.json"))
      << "maps/keywest.json is no longer what its documented import command makes";
  const Result v = run("validate " + kSource + "/maps/keywest.json");
  ASSERT_EQ(v.code, 0) << v.output;
  for (const char* needle : {"landmarks: 67 (67 points, 0 polygons", "target:    WRECKS_02261104C63D1CCC",
                             "obstacles: 3", "origin:    lat 24.5420700, lon -81.8146400", "spacing:"})
    EXPECT_NE(v.output.find(needle), std::string::npos) << needle << "\n" << v.output;
}

TEST(Cli, RegmapOnAGeoreferencedMapAlsoWritesAnRfc7946Layer) {
  const fs::path out = fresh_dir("regmap_geo");
  const Result r =
      run("regmap " + kSource +
          "/maps/keywest.json --landmark OBSTRN_0226267F3B821CCC --heading-deg 90 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  ASSERT_TRUE(fs::exists(out / "regmap.local.geojson"));
  ASSERT_TRUE(fs::exists(out / "regmap.geojson"));
  const std::vector<std::string> problems = rfc7946::problems(file_text(out / "regmap.geojson"));
  EXPECT_TRUE(problems.empty()) << ::testing::PrintToString(problems);
  EXPECT_NE(file_text(out / "regmap.geojson").find("\"layer\":\"regmap\""), std::string::npos);
}

TEST(Cli, BadMemoryBudgetExitsTwoAndSaysWhy) {
  const fs::path out = fresh_dir("plan_memory");
  for (const char* mb : {"10", "100.5", "-1", "9999999"}) {
    const Result r =
        run("plan " + kSource + "/maps/default.json --memory-mb " + mb + " --out " + out.string());
    EXPECT_EQ(r.code, 2) << mb << "\n" << r.output;
    EXPECT_NE(r.output.find("--memory-mb: must be a whole number of MiB from 64"), std::string::npos)
        << r.output;
    EXPECT_FALSE(fs::exists(out)) << mb;
  }
}

// The libraries name parameters (revisit::Parameter, e.g. "cell_deg"); the command line says
// the flag the user typed.
TEST(Cli, LibraryMessagesNameTheFlags) {
  const std::string map = kSource + "/maps/default.json";
  const fs::path out = fresh_dir("flags");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"pave " + map + " --set regmap --eps 1", "--landmark: required for the set regmap"},
      {"pave " + map + " --set regmap --landmark L1 --cell-deg 50 --eps 1", "--cell-deg: must be a number"},
      {"pave " + map + " --set back --to L2 --cell-deg 7 --eps 1", "--cell-deg: 7"},
      {"pave " + map + " --set nonsense --eps 1", "--set: unknown set 'nonsense'"},
      {"pave " + map + " --set backf --to L2 --from L2 --eps 1", "--from: names the goal landmark 'L2'"},
  };
  for (const auto& [args, message] : cases) {
    const Result r = run(args + " --out " + out.string());
    EXPECT_EQ(r.code, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find("revisit: error: " + message), std::string::npos) << args << "\n" << r.output;
  }
}

TEST(Cli, PlanOnAGeoreferencedMapAlsoWritesRfc7946Layers) {
  const fs::path out = fresh_dir("plan_geo");
  const Result r = run("plan " + kSource + "/maps/keywest.json --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  ASSERT_TRUE(fs::exists(out / "layers.geojson"));
  const std::vector<std::string> problems = rfc7946::problems(file_text(out / "layers.geojson"));
  EXPECT_TRUE(problems.empty()) << ::testing::PrintToString(problems);
  for (const char* layer : {"\"layer\":\"leg\"", "\"layer\":\"departure\"", "\"layer\":\"a2d\"",
                            "\"layer\":\"obstacle\"", "\"layer\":\"start\""})
    EXPECT_NE(file_text(out / "layers.geojson").find(layer), std::string::npos) << layer;
}

TEST(Cli, LaunchOnKeyWestWritesItsRegionByLandmarkInBothFramesAndAnswersForAPoint) {
  const fs::path out = fresh_dir("launch");
  const Result r = run("launch " + kSource + "/maps/keywest.json --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("launch region: "), std::string::npos) << r.output;
  ASSERT_TRUE(fs::exists(out / "launch.local.geojson"));
  ASSERT_TRUE(fs::exists(out / "launch.svg"));
  const std::vector<std::string> problems = rfc7946::problems(file_text(out / "launch.geojson"));
  EXPECT_TRUE(problems.empty()) << ::testing::PrintToString(problems);
  // One feature for the union; per first landmark one with its headings and cost, the target
  // (cost 0) among them; no per-heading parts without --parts.
  const nlohmann::json layers = nlohmann::json::parse(file_text(out / "launch.local.geojson"));
  int unions = 0, landmarks = 0;
  double union_area = 0, largest = 0;
  bool target = false;
  std::vector<double> vertex;  // of the union's first ring
  for (const nlohmann::json& f : layers.at("features")) {
    const nlohmann::json& p = f.at("properties");
    EXPECT_NE(p.at("layer"), "launch_part");
    if (p.at("layer") == "launch") {
      ++unions;
      EXPECT_EQ(p.at("side"), "inner");
      union_area = p.at("area_m2").get<double>();
      vertex = f.at("geometry").at("coordinates").at(0).at(0).at(0).get<std::vector<double>>();
    }
    if (p.at("layer") != "launch_landmark") continue;
    ++landmarks;
    EXPECT_EQ(p.at("side"), "inner");
    EXPECT_TRUE(p.at("landmark_id").is_string());
    EXPECT_TRUE(p.at("headings_deg").is_string());
    EXPECT_GT(p.at("heading_count").get<int>(), 0);
    EXPECT_GE(p.at("cost_m").get<double>(), 0);
    largest = std::max(largest, p.at("area_m2").get<double>());
    target =
        target || (p.at("landmark_id") == "WRECKS_02261104C63D1CCC" && p.at("cost_m").get<double>() == 0);
  }
  EXPECT_EQ(unions, 1);
  EXPECT_GT(landmarks, 0);
  EXPECT_TRUE(target);
  EXPECT_GE(union_area, largest);
  // A written vertex of the union (inside the exact region) has a plan; the answer writes
  // nothing and names its first landmark.
  ASSERT_EQ(vertex.size(), 2u);
  const fs::path at_out = fresh_dir("launch-at");
  const auto exact = [](double v) {
    char text[40];
    std::snprintf(text, sizeof text, "%.17g", v);  // the written double itself
    return std::string(text);
  };
  const Result at = run("launch " + kSource + "/maps/keywest.json --out " + at_out.string() + " --at " +
                        exact(vertex[0]) + " " + exact(vertex[1]));
  ASSERT_EQ(at.code, 0) << at.output;
  EXPECT_NE(at.output.find("first landmark "), std::string::npos) << at.output;
  EXPECT_NE(at.output.find("chain cost "), std::string::npos) << at.output;
  EXPECT_FALSE(fs::exists(at_out)) << "launch --at wrote files";
  // Far outside every launch box: a certified no-plan, exit 1.
  const Result none = run("launch " + kSource + "/maps/keywest.json --at -5000 -5000");
  EXPECT_EQ(none.code, 1) << none.output;
  EXPECT_NE(none.output.find("no certified plan from (-5000.000, -5000.000)"), std::string::npos)
      << none.output;
}

TEST(Cli, ATourPlanNamesItsTourAndSimulates) {
  const fs::path out = fresh_dir("tour");
  const std::string map = kSource + "/maps/default-tour.json";
  const Result r = run("plan " + map + " --simulate 200 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("tour: start -> W2 -> W1 -> T"), std::string::npos) << r.output;
  const nlohmann::json plan = nlohmann::json::parse(file_text(out / "plan.json"));
  EXPECT_EQ(plan.at("tour"), nlohmann::json::array({"W2", "W1", "T"}));
  EXPECT_EQ(plan.at("parameters").at("margin_m"), 0.001);
  const Result v = run("validate " + map);
  for (const char* t : {"target 1: T", "target 2: W1", "target 3: W2"})
    EXPECT_NE(v.output.find(t), std::string::npos) << v.output;
}

TEST(Cli, WholeDivesRelocatingOnTheDeparturePointsAllSucceedAndTheNaiveRuleFails) {
  const fs::path out = fresh_dir("dives");
  const std::string map = kSource + "/maps/default.json";
  ASSERT_EQ(run("plan " + map + " --out " + out.string()).code, 0);
  const std::string plan = (out / "plan.json").string();
  // Every leg after the first says where it starts, and the fix agrees with the point.
  const nlohmann::json p = nlohmann::json::parse(file_text(out / "plan.json"));
  for (std::size_t k = 1; k < p.at("legs").size(); ++k) {
    const auto& leg = p.at("legs")[k];
    EXPECT_EQ(leg.at("departure_point").size(), 2u);
    EXPECT_GT(leg.at("clearance_m").get<double>(), 0);
    const std::string reference = leg.at("from_landmark").at("reference");
    EXPECT_TRUE(reference == "point" || (reference == "first_vertex" && leg.at("from") == "S1")) << reference;
    EXPECT_GE(leg.at("from_landmark").at("bearing_deg").get<double>(), 0);
    EXPECT_LT(leg.at("from_landmark").at("bearing_deg").get<double>(), 360);
    EXPECT_GT(leg.at("from_landmark").at("range_m").get<double>(), 0);
  }
  const Result dives = run("simulate " + map + " " + plan + " --dive 300 --out " + (out / "dives").string());
  EXPECT_EQ(dives.code, 0) << dives.output;
  EXPECT_NE(dives.output.find("300 succeeded, 0 failed"), std::string::npos) << dives.output;
  EXPECT_TRUE(fs::exists(out / "dives" / "dives.local.geojson"));
  const Result naive = run("simulate " + map + " " + plan + " --dive 300 --switch-at-detection --out " +
                           (out / "naive").string());
  EXPECT_EQ(naive.code, 1) << naive.output;
  EXPECT_NE(naive.output.find("FIRST FAILURE dive"), std::string::npos) << naive.output;
  // The printed command flies the failing dive again, alone, and fails the same way.
  const auto at = naive.output.find("reproduce: revisit ");
  ASSERT_NE(at, std::string::npos);
  const std::string again = naive.output.substr(at + 19, naive.output.find('\n', at) - at - 19);
  const Result replay = run(again + " --out " + (out / "replay").string());
  EXPECT_EQ(replay.code, 1) << replay.output;
  EXPECT_NE(replay.output.find("0 succeeded, 1 failed"), std::string::npos) << replay.output;
  // Bad uses exit 2.
  for (const std::string& bad :
       {std::string(" --dive 0"), std::string(" --dive 5 --leg 1 --point 30 100"),
        std::string(" --switch-at-detection"), std::string(" --dive 5 --first-dive -1")})
    EXPECT_EQ(run("simulate " + map + " " + plan + bad + " --out " + (out / "bad").string()).code, 2) << bad;
  EXPECT_FALSE(fs::exists(out / "bad"));
}

TEST(Cli, APlanWhoseFixDisagreesWithItsDeparturePointIsRefused) {
  const fs::path out = fresh_dir("fix");
  const std::string map = kSource + "/maps/default.json";
  ASSERT_EQ(run("plan " + map + " --out " + out.string()).code, 0);
  nlohmann::json p = nlohmann::json::parse(file_text(out / "plan.json"));
  p["legs"][1]["from_landmark"]["range_m"] = p["legs"][1]["from_landmark"]["range_m"].get<double>() + 0.5;
  const fs::path bad = out / "moved.json";
  std::ofstream(bad) << p.dump(2);
  const Result r = run("simulate " + map + " " + bad.string() + " --dive 5 --out " + (out / "d").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("legs[1].from_landmark"), std::string::npos) << r.output;
  // A plan without departure points (an older plan.json) cannot fly relocations.
  p = nlohmann::json::parse(file_text(out / "plan.json"));
  for (auto& leg : p["legs"])
    leg.erase("departure_point"), leg.erase("clearance_m"), leg.erase("from_landmark");
  std::ofstream(bad) << p.dump(2);
  const Result old = run("simulate " + map + " " + bad.string() + " --dive 5 --out " + (out / "d").string());
  EXPECT_EQ(old.code, 2) << old.output;
  EXPECT_NE(old.output.find("has no departure_point"), std::string::npos) << old.output;
}

TEST(Cli, EveryExitCodeMeansWhatTheReadmeSays) {
  // 0 success, 1 a certified no-plan, 2 bad input, 3 a bug of ours, 4 stopped at the limit.
  const fs::path out = fresh_dir("exits");
  const std::string map = kSource + "/maps/default.json";
  EXPECT_EQ(run("plan " + map + " --out " + (out / "found").string()).code, 0);
  nlohmann::json far = nlohmann::json::parse(file_text(map));
  far["target"]["point"] = {400, -300};
  fs::create_directories(out);
  std::ofstream(out / "far.json") << far.dump();
  EXPECT_EQ(run("plan " + (out / "far.json").string() + " --out " + (out / "none").string()).code, 1);
  EXPECT_EQ(run("plan " + (out / "missing.json").string() + " --out " + (out / "bad").string()).code, 2);
  ::setenv("REVISIT_TEST_INTERNAL_ERROR", "1", 1);
  const Result bug = run("plan " + map + " --out " + (out / "bug").string());
  ::unsetenv("REVISIT_TEST_INTERNAL_ERROR");
  EXPECT_EQ(bug.code, 3) << bug.output;
  EXPECT_NE(bug.output.find("this is a bug, not your input"), std::string::npos) << bug.output;
  const Result version = run("--version");
  EXPECT_EQ(version.code, 0);
  EXPECT_NE(bug.output.find(version.output.substr(0, version.output.find('\n'))), std::string::npos)
      << bug.output << " / " << version.output;
  const Result stopped = run("plan " + kSource + "/maps/keywest-imaging.json --time-limit-s 0.05 --out " +
                             (out / "late").string());
  EXPECT_EQ(stopped.code, 4) << stopped.output;
  EXPECT_FALSE(fs::exists(out / "late"));
}

TEST(Cli, ProgressToAPipeIsAFewLinesAndQuietIsSilent) {
  // stderr is a pipe here: at most one progress line per 5 s, each ending its line, and none
  // with --quiet (the imaging map plans in about a second, so its progress shows once).
  const fs::path out = fresh_dir("progress");
  const std::string map = kSource + "/maps/keywest-imaging.json";
  const Result loud = run("plan " + map + " --out " + (out / "a").string());
  ASSERT_EQ(loud.code, 0) << loud.output;
  EXPECT_EQ(loud.output.find('\r'), std::string::npos) << loud.output;
  const Result quiet = run("plan " + map + " --quiet --out " + (out / "b").string());
  ASSERT_EQ(quiet.code, 0) << quiet.output;
  EXPECT_EQ(quiet.output.find("candidate edges evaluated ("), std::string::npos) << quiet.output;
}

TEST(Cli, ValidateListsEveryProblemAndExitsTwo) {
  const std::string map = kSource + "/tests/data/bad/many_problems.json";
  const Result r = run("validate " + map);
  EXPECT_EQ(r.code, 2) << r.output;
  std::size_t lines = 0;
  for (std::size_t at = r.output.find("revisit: error: " + map); at != std::string::npos;
       at = r.output.find("revisit: error: " + map, at + 1))
    ++lines;
  EXPECT_EQ(lines, 5u) << r.output;
  EXPECT_NE(r.output.find("not a valid map (5 problems)"), std::string::npos) << r.output;
}

}  // namespace
