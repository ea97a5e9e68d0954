// revisit export: a plan.json as a mission for a vehicle — MOOS-IvP behaviours and an
// operator's sheet (io/mission/moos.h), written atomically.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "commands.h"
#include "revisit/core/error.h"
#include "revisit/io/files/output.h"
#include "revisit/io/files/user_file.h"
#include "revisit/io/map/map_reader.h"
#include "revisit/io/plan/plan_file.h"
#include "revisit/revisit.h"

namespace revisit::cli {
namespace {

namespace fs = std::filesystem;

struct ExportOptions {
  std::string plan;
  std::string format;
  std::string map;  ///< default: the map file named in plan.json
  std::optional<double> depth_m, speed_mps;
  double turn_s = 0;
  double lead_in_m = 15;
  double dive_timeout_s = 0;
  std::string out;
};

/// Exit code for a plan file that holds no plan: 1, as `revisit plan` gives for it (a
/// certified no-plan is an outcome, not bad input).
constexpr int kNoPlan = 1;

/// The map file the plan names (plan.json's map.file), if it has one.
std::string map_named_by(const std::string& plan_path) {
  const std::string text = io::files::read_user_file(plan_path, "plan file", io::files::kMaxPlanBytes);
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded())
    throw Error(plan_path + ": not valid JSON; give a plan.json written by `revisit plan`");
  if (j.is_object() && j.contains("map") && j["map"].is_object() && j["map"].contains("file") &&
      j["map"]["file"].is_string())
    return j["map"]["file"].get<std::string>();
  return "";
}

int run_export(const ExportOptions& o) {
  if (o.format != "moos-ivp")
    throw Error("--format " + o.format + ": unknown format; give --format moos-ivp");
  std::string map_path = o.map;
  if (map_path.empty()) {
    map_path = map_named_by(o.plan);
    if (map_path.empty())
      throw Error(o.plan +
                  ": map.file: the plan does not name its map; give the map it was made for with --map MAP");
    std::error_code ec;
    // As written at plan time (relative to where `revisit plan` ran), else beside the plan.
    const fs::path beside = fs::path(o.plan).parent_path() / map_path;
    if (!fs::is_regular_file(map_path, ec) && fs::path(map_path).is_relative() &&
        fs::is_regular_file(beside, ec))
      map_path = beside.string();
    if (!fs::exists(map_path, ec))
      throw Error(o.plan + ": map.file: \"" + io::files::printable(map_path, 200) +
                  "\" (the map the plan was made with) is not found from here; "
                  "give the map with --map MAP (or run from where the plan was made)");
    // It exists: a folder, a device, a FIFO or a kernel file is named as what it is, by the
    // same check as every reader (never opened as a map).
    try {
      io::files::check_user_file(map_path, "map file", io::files::kMaxMapBytes);
    } catch (const Error& e) {
      throw Error(o.plan + ": map.file: " + e.what() +
                  "; or give the map the plan was made with as --map MAP");
    }
  }
  const Map map = io::map::read_map(map_path);
  // The output rule (README): before the plan is read, so that a refused or no_plan plan
  // removes an earlier export's mission from the folder rather than leave it to be flown as
  // this plan's (the map names the .bhv).
  io::files::OutputDir dir(o.out, export_outputs(map));
  const io::plan::PlanFile plan = io::plan::read_plan(o.plan, map);
  if (!plan.found) {
    std::cerr
        << "revisit: " << o.plan << ": status: no_plan ("
        << (plan.reason.empty() ? "no reason given" : plan.reason)
        << "): no mission to export, nothing written (an earlier mission in the folder is removed); plan "
           "again (another map, method or heading cell)\n";
    return kNoPlan;
  }
  ExportRequest request;
  request.speed_mps = o.speed_mps;
  request.depth_m = o.depth_m.value_or(0);
  request.turn_s = o.turn_s;
  request.lead_in_m = o.lead_in_m;
  request.dive_timeout_s = o.dive_timeout_s;
  request.plan_source = o.plan;
  const std::vector<std::pair<std::string, std::string>> files = export_mission(map, plan, request);
  const auto& [bhv, text] = files.front();
  std::size_t behaviours = 0;
  for (std::size_t at = text.find("\nBehavior = "); at != std::string::npos;
       at = text.find("\nBehavior = ", at + 1))
    ++behaviours;
  for (const auto& [name, content] : files) dir.write(name, content);
  dir.commit();
  std::cout << "wrote " << dir.final_path(bhv).string() << " (" << plan.legs.size() << " legs, " << behaviours
            << " behaviours) and " << dir.final_path(files.back().first).string() << "\n";
  return 0;
}

}  // namespace

void add_export(CLI::App& app, Runner& run) {
  auto o = std::make_shared<ExportOptions>();
  CLI::App* sub = app.add_subcommand(
      "export",
      "Export a plan as a vehicle mission: MOOS-IvP behaviours (.bhv) for pHelmIvP and the operator's "
      "contract (mission.md); "
      "exit 1, nothing written, for a plan file with status no_plan");
  sub->add_option("plan", o->plan, "plan.json written by `revisit plan`")->required();
  sub->add_option("--format", o->format, "mission format: moos-ivp")->required();
  sub->add_option("--map", o->map,
                  "the map the plan was made for (default: the map file named in plan.json, from here or "
                  "beside the plan)");
  sub->add_option("--depth-m", o->depth_m, "commanded depth on every leg, metres (default 0)");
  sub->add_option(
      "--speed-mps", o->speed_mps,
      "commanded speed, m/s (default: the map's; another speed rescales the timeouts from the distances)");
  sub->add_option(
         "--turn-s", o->turn_s,
         "method 2: seconds the turn on the spot may take, added to the timeout of every leg but the first")
      ->capture_default_str();
  sub->add_option("--lead-in-m", o->lead_in_m,
                  "how far behind each departure point the approach on the leg's heading starts, metres")
      ->capture_default_str();
  sub->add_option("--dive-timeout-s", o->dive_timeout_s,
                  "time limit of the dive at the start point, seconds (0: leg 1's longest duration)")
      ->capture_default_str();
  sub->add_option("--out", o->out, "folder to write <map name>.bhv and mission.md into")->required();
  sub->callback([&run, o] { run = [o] { return run_export(*o); }; });
}

}  // namespace revisit::cli
