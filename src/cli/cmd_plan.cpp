// revisit plan and revisit launch: a certified plan to revisit the target (paper §IV-D-2 and
// §V, Fig. 8), and the certified launch region — the library's revisit::plan and
// revisit::launch (revisit/revisit.h), their tables printed and their files written.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "commands.h"
#include "common.h"
#include "revisit/core/error.h"
#include "revisit/geometry/polygon_ops.h"
#include "revisit/io/files/output.h"
#include "revisit/io/map/map_reader.h"
#include "revisit/io/plan/plan_file.h"
#include "revisit/revisit.h"
#include "revisit/sim/dive.h"
#include "revisit/viz/html_page.h"

namespace revisit::cli {
namespace {

// Whole dives drawn on plan.html (seed 1, the first two at the extreme biases and speeds).
constexpr int kPageDives = 20;

/// This process's peak resident memory, MiB, from /proc/self/status (VmHWM: the memory of
/// this program image only — getrusage would also count what a parent held when it forked
/// us), or −1 where there is no such file.
double peak_resident_mib() {
  std::FILE* f = std::fopen("/proc/self/status", "r");
  if (!f) return -1;
  char line[256];
  double kib = -1;
  while (std::fgets(line, sizeof line, f))
    if (std::sscanf(line, "VmHWM: %lf kB", &kib) == 1) break;
  std::fclose(f);
  return kib > 0 ? kib / 1024 : -1;
}

struct PlanCliOptions {
  std::string map;
  int method = 1;
  std::string out = "out/plan";
  double heading_cell_deg = 2.5;
  int k = 8;
  std::optional<double> tol_m;  // nothing: motion::default_tol_m
  double margin_m = kDefaultMargin_m;
  int threads = 0;
  double memory_mb = 2048;  ///< the caches' memory budget, MiB (a whole number)
  bool full_graph = false;
  bool in_order = false;  ///< a tour visits its targets in the map's order
  double relocation_error_m = 0;
  std::optional<double> current_mps;  ///< --current-mps (nothing: the map's)
  int simulate = 0;                   ///< trajectories per leg to simulate the plan with (0: none)
  double time_limit_s = 0;            ///< --time-limit-s (0: none)
  /// Also write plan.html, the layers in the browser viewer (viz/).
  bool html = false;
  bool quiet = false;             ///< --quiet: no progress lines
  bool miss_robust = false;       ///< --miss-robust: plan only with miss-robust legs
  bool recovery = false;          ///< --recovery: a certified recovery from every leg's timeout region
  double recovery_turn_m = 0;     ///< --recovery-turn-m: how far the turn onto a recovery may go
  bool launch_parts = false;      ///< launch --parts: every (landmark, heading) part in the layers
  std::vector<double> at;         ///< launch --at X Y: one point's answer (local metres)
  std::vector<double> at_lonlat;  ///< launch --at-lonlat LON LAT: the same in WGS-84 degrees
};

/// The library's request for these flags, with the progress line.
PlanRequest request_of(const PlanCliOptions& o, const std::shared_ptr<Progress>& progress) {
  PlanRequest r;
  r.method = o.method;
  r.heading_cell_deg = o.heading_cell_deg;
  r.k = o.k;
  r.tol_m = o.tol_m;
  r.margin_m = o.margin_m;
  r.threads = capped_threads(o.threads);
  r.memory_mb = o.memory_mb;
  r.full_graph = o.full_graph;
  r.in_order = o.in_order;
  r.relocation_error_m = o.relocation_error_m;
  r.current_mps = o.current_mps;
  r.miss_robust = o.miss_robust;
  r.recovery = o.recovery;
  r.recovery_turn_m = o.recovery_turn_m;
  r.launch_parts = o.launch_parts;
  r.map_file = o.map;
  r.control.time_limit_s = o.time_limit_s;
  r.control.progress = [progress](const revisit::Progress& p) {
    if (p.stage == "edges")
      // The search stops at the target, usually long before every candidate: an upper bound.
      progress->show("revisit: %d of at most %d candidate edges evaluated (%d valid), %.1f s", p.done,
                     p.total, p.found, p.seconds);
    else
      // Every first leg is computed: the time left is estimated from the rate so far.
      progress->show(
          "revisit: launch: %d of %d first legs computed (%d reach their landmark), %.1f s, about %.0f s "
          "left",
          p.done, p.total, p.found, p.seconds, p.done > 0 ? p.seconds * (p.total - p.done) / p.done : 0);
  };
  return r;
}

/// Runs the library call `work`; the progress line ends either way.
template <class F>
auto run_search(Progress& progress, F&& work) {
  try {
    auto result = work();
    progress.finish();
    return result;
  } catch (...) {
    progress.finish();
    throw;
  }
}

void print_warnings(const std::vector<std::string>& warnings) {
  std::fflush(stdout);  // after the table
  for (const std::string& w : warnings) std::fprintf(stderr, "revisit: warning: %s\n", w.c_str());
}

void print_table(const Map& map, const io::plan::PlanFile& plan) {
  std::printf("%-8s %-8s %12s %14s %12s %19s %19s  %s\n", "from", "to", "heading_deg", "departure_m2",
              "clearance_m", "distance_m", "duration_s", "miss_robust");
  int robust = 0;
  for (const io::plan::PlanLeg& leg : plan.legs) {
    const bool miss_robust = leg.miss_robust.value_or(false);
    robust += miss_robust;
    std::printf("%-8s %-8s %12.2f %14.3f %12s %8.1f .. %7.1f %8.1f .. %7.1f  %s\n",
                io::plan::node_name(map, leg.from).c_str(), io::plan::node_name(map, leg.to).c_str(),
                leg.heading_deg, leg.departure_area_m2,
                leg.relocation ? fixed(leg.relocation->clearance_m, 3).c_str() : "-", leg.distance_m[0],
                leg.distance_m[1], leg.duration_s[0], leg.duration_s[1],
                miss_robust ? "yes" : ("no (a miss may detect " + leg.miss_risk + ")").c_str());
  }
  std::printf(
      "%d of %zu legs are miss-robust (a missed goal then ends in a timeout, never in a wrong "
      "association)\n",
      robust, plan.legs.size());
  if (plan.tour.size() > 1) {
    std::string tour;
    for (int t : plan.tour) tour += (tour.empty() ? "" : " -> ") + io::plan::node_name(map, t);
    std::printf("tour: start -> %s\n", tour.c_str());
  }
  std::printf("total cost %.1f m over %zu legs (%d of %d candidate edges evaluated)\n", plan.cost_m,
              plan.legs.size(), plan.evaluated_edges, plan.candidate_edges);
}

void print_recoveries(const Map& map, const io::plan::PlanFile& plan) {
  int covered = 0;
  for (std::size_t k = 0; k < plan.legs.size(); ++k) {
    const io::plan::PlanLeg& leg = plan.legs[k];
    covered += !leg.recovery.empty();
    std::string resume;  // a recovery to where a later leg starts: the plan resumes there
    if (const auto j = io::plan::resumed_leg(plan.legs, k, map))
      resume = ", where leg " + std::to_string(*j) + " starts: the plan resumes there";
    if (!leg.recovery.empty())
      std::printf("leg %zu recovery from its timeout region: %zu legs to %s%s\n", k, leg.recovery.size(),
                  io::plan::node_name(map, leg.resumes_at).c_str(), resume.c_str());
    else
      std::printf("leg %zu: no recovery from its timeout region: %s\n", k, leg.no_recovery.c_str());
  }
  std::printf("%d of %zu legs have a certified recovery from their timeout region\n", covered,
              plan.legs.size());
}

int run_plan(const PlanCliOptions& o) {
  // Before any output folder exists: a build without the viewer must not leave half a run.
  if (o.html && !viz::viewer_available()) throw Error(viz::viewer_missing_reason());
  const Map map = io::map::read_map(o.map);
  // Before the search: a folder that cannot be written is said at once, and a run that stops
  // leaves no plan of an earlier run there to be taken for its answer.
  io::files::OutputDir out(o.out, plan_outputs());
  auto progress = std::make_shared<Progress>(o.quiet);
  const PlanResult result =
      run_search(*progress, [&] { return revisit::plan(map, request_of(o, progress)); });
  const io::plan::PlanFile& file = result.file;
  std::vector<std::pair<std::string, std::string>> page;
  if (o.html) {
    std::vector<viz::LayerFile> layers{{"layers.local.geojson", result.layers}};
    if (file.found) {
      // What the vehicle will do: the tracks of a few whole dives (simulate --dive), in the
      // plan's water.
      const Map planned = with_current(map, o.current_mps);
      sim::DiveOptions dives;
      dives.dives = kPageDives;
      dives.kept_dives = kPageDives;
      layers.push_back({"dives.local.geojson",
                        dive_layers(planned, file, sim::simulate_dives(planned, file, dives)).to_string()});
    }
    page.emplace_back("plan.html", viz::html_page("plan " + map.name, layers));
  }
  std::vector<std::string> written_files;
  for (const auto& files : {plan_files(result), page})
    for (const auto& [name, text] : files) {
      out.write(name, text);
      written_files.push_back(out.final_path(name).string());
    }
  out.commit();
  if (file.found) {
    print_table(map, file);
    if (o.recovery) print_recoveries(map, file);
  } else {
    std::printf("no plan at this resolution: %s\n", file.reason.c_str());
  }
  print_warnings(result.warnings);
  std::string written;
  for (const std::string& f : written_files) written += (written.empty() ? "" : ", ") + f;
  std::printf("planned in %.2f s; wrote %s\n", result.seconds, written.c_str());
  if (const double peak = peak_resident_mib(); peak > 0) {
    std::printf("peak memory %.0f MiB\n", peak);
    warn_memory_budget(peak, o.memory_mb);
  }
  if (!file.found) return 1;
  // Validate the file just written, exactly as `revisit simulate MAP plan.json` would.
  if (o.simulate > 0) return simulate_plan_file(map, o.map, written_files.front(), o.simulate, 1, o.out);
  return 0;
}

/// `launch --at X Y` (or `--at-lonlat`): where one point leads, from a plan of that point
/// alone; writes nothing. Exit 0 with a plan, 1 without.
int run_launch_at(const PlanCliOptions& o, const Map& map) {
  const Vec2 p = o.at.empty() ? to_local(map, o.at_lonlat[0], o.at_lonlat[1]) : Vec2{o.at[0], o.at[1]};
  auto progress = std::make_shared<Progress>(o.quiet);
  const LaunchAt at = run_search(*progress, [&] { return launch_at(map, p, request_of(o, progress)); });
  const std::string where = "(" + fixed(p.x, 3) + ", " + fixed(p.y, 3) + ")";
  if (!at.found) {
    std::printf("no certified plan from %s: %s (computed in %.2f s)\n", where.c_str(), at.reason.c_str(),
                at.seconds);
    return 1;
  }
  std::printf(
      "from %s: first landmark %s at heading %.1f deg; chain cost %.1f m from %s on (the plan: %d %s, "
      "%.1f m); computed in %.2f s\n",
      where.c_str(), at.landmark_id.c_str(), at.heading_deg, at.chain_cost_m, at.landmark_id.c_str(), at.legs,
      at.legs == 1 ? "leg" : "legs", at.cost_m, at.seconds);
  return 0;
}

int run_launch(const PlanCliOptions& o) {
  if (o.html && !viz::viewer_available()) throw Error(viz::viewer_missing_reason());  // as in run_plan
  const Map map = io::map::read_map(o.map);
  if (!o.at.empty() || !o.at_lonlat.empty()) return run_launch_at(o, map);
  io::files::OutputDir out(o.out, launch_outputs());  // before the search, as in run_plan
  auto progress = std::make_shared<Progress>(o.quiet);
  const LaunchResult region =
      run_search(*progress, [&] { return revisit::launch(map, request_of(o, progress)); });
  std::vector<std::pair<std::string, std::string>> outputs = launch_files(region);
  if (o.html)
    outputs.emplace_back("launch.html",
                         viz::html_page("launch " + map.name, {{"launch.local.geojson", region.layers}}));
  std::vector<std::string> files;
  for (const auto& [name, text] : outputs) {
    out.write(name, text);
    files.push_back(out.final_path(name).string());
  }
  out.commit();
  print_warnings(region.warnings);

  // Per first landmark: its headings, its cost to the target, the area of its parts.
  std::printf("%-28s %9s %10s %12s\n", "first landmark", "headings", "cost_m", "area_m2");
  for (const LaunchLandmark& l : region.landmarks)
    std::printf("%-28s %9d %10.1f %12.1f\n", l.id.c_str(), l.headings, l.cost_m, l.area_m2);
  std::printf(
      "launch region: %.1f m2 from %zu first landmarks (%d parts); %d landmarks (the target included) have "
      "a certified chain to the target (%d edges evaluated)\n",
      region.area_m2, region.landmarks.size(), region.part_count, region.reachable_landmarks,
      region.evaluated_edges);
  std::string written;
  for (const std::string& f : files) written += (written.empty() ? "" : ", ") + f;
  std::printf("computed in %.2f s; wrote %s\n", region.seconds, written.c_str());
  warn_memory_budget(peak_resident_mib(), o.memory_mb);
  if (region.landmarks.empty()) {
    std::printf(
        "no launch point at this resolution: no first leg certainly detects a landmark that reaches the "
        "target\n");
    return 1;
  }
  return 0;
}
}  // namespace

namespace {

/// The options plan and launch share (the map, the method and the search's resolution).
void add_search_options(CLI::App* sub, PlanCliOptions& o) {
  sub->add_option("map", o.map, "map file (JSON)")->required();
  sub->add_option("--method", o.method, "departure method: 1 leave while seeing, 2 turn on the spot")
      ->capture_default_str();
  sub->add_option("--out", o.out, "output folder")->capture_default_str();
  sub->add_option("--heading-cell-deg", o.heading_cell_deg, "heading cell width, degrees (divides 360)")
      ->capture_default_str();
  sub->add_option("--k", o.k, "candidate edges per landmark: the K nearest, plus the target")
      ->capture_default_str();
  sub->add_option("--tol-m", o.tol_m, kTolHelp);
  add_margin_option(sub, o.margin_m);
  sub->add_option("--threads", o.threads,
                  "worker threads: the search's edge with its headings shared out, or several edges at once "
                  "(0: all cores)")
      ->capture_default_str();
  sub->add_option("--relocation-error-m", o.relocation_error_m, "relocation error radius, metres")
      ->capture_default_str();
  add_current_option(sub, o.current_mps);
  sub->add_option(
         "--memory-mb", o.memory_mb,
         "memory budget, MiB: the caches of exact sets evict their least recently used entries to stay "
         "within it (recomputed on demand, same plan)")
      ->capture_default_str();
  add_time_limit_option(sub, o.time_limit_s);
  add_quiet_option(sub, o.quiet);
}

}  // namespace

void add_plan(CLI::App& app, Runner& run) {
  auto o = std::make_shared<PlanCliOptions>();
  CLI::App* sub =
      app.add_subcommand("plan", "A certified plan to revisit the map's target, or a certified no-plan");
  add_search_options(sub, *o);
  sub->add_flag("--full-graph", o->full_graph,
                "evaluate every candidate edge, each with a working heading (draws the graph like Fig. 8)");
  sub->add_flag(
      "--in-order", o->in_order,
      "a map with \"targets\": visit them in the map's order (default: the order of least certified cost)");
  sub->add_option("--simulate", o->simulate,
                  "then simulate the plan: trajectories per leg (0: no simulation, at most 1000000)")
      ->check(CLI::Range(0, 1000000));
  sub->add_flag(
      "--miss-robust", o->miss_robust,
      "plan only with miss-robust legs: should a leg's goal be missed, nothing else can be detected "
      "(nor an obstacle entered) before its timeout, so a miss ends in a timeout, never in a wrong "
      "association");
  sub->add_flag(
      "--recovery", o->recovery,
      "also plan, per leg, a certified recovery from its timeout region (the convex hull of where "
      "the vehicle may be when the leg times out) to the target, or failing that to where a later leg "
      "starts (the plan resumes there), or say why there is none");
  sub->add_option("--recovery-turn-m", o->recovery_turn_m,
                  "with --recovery: how far the vehicle may move while it turns, at a timeout, onto the "
                  "recovery's first heading (metres; each recovery holds from the timeout region grown by "
                  "it; the MOOS-IvP export flies recoveries only when it is > 0)");
  sub->add_flag("--html", o->html,
                "also write plan.html: the layers in the browser viewer, one self-contained page");
  sub->callback([&run, o] { run = [o] { return run_plan(*o); }; });
}

void add_launch(CLI::App& app, Runner& run) {
  auto o = std::make_shared<PlanCliOptions>();
  o->out = "out/launch";
  CLI::App* sub = app.add_subcommand(
      "launch", "The certified launch region: every point from which a certified plan to the target exists");
  add_search_options(sub, *o);
  sub->add_flag("--html", o->html,
                "also write launch.html: the region in the browser viewer, where a click says where a point "
                "leads");
  sub->add_flag("--parts", o->launch_parts,
                "also write every (first landmark, heading) part as its own feature (layer launch_part); "
                "by default the union and one feature per first landmark");
  CLI::Option* at = sub->add_option("--at", o->at,
                                    "X Y (local metres): only where this point leads (its first landmark, "
                                    "heading and chain cost), from a plan of that point; writes nothing")
                        ->expected(2);
  CLI::Option* at_lonlat =
      sub->add_option("--at-lonlat", o->at_lonlat, "LON LAT (WGS-84 degrees, a map with an origin): as --at")
          ->expected(2);
  at->excludes(at_lonlat);
  sub->callback([&run, o] { run = [o] { return run_launch(*o); }; });
}

}  // namespace revisit::cli
