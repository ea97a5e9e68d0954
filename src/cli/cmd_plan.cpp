// revisit plan: a certified plan to revisit the target (paper §IV-D-2 and §V, Fig. 8).
#include <atomic>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.h"
#include "common.h"
#include "revisit/core/error.h"
#include "revisit/core/plain_geometry.h"
#include "revisit/core/time_limit.h"
#include "revisit/core/units.h"
#include "revisit/geometry/polygon_ops.h"
#include "revisit/io/map_reader.h"
#include "revisit/io/output.h"
#include "revisit/io/plan_file.h"
#include "revisit/planning/plan_output.h"
#include "revisit/planning/planner.h"
#include "revisit/viz/html_page.h"

namespace revisit::cli {
namespace {

// --memory-mb bounds: under 64 MiB the process (libraries, map, prototypes) barely fits.
constexpr int kMinMemoryMb = 64;
constexpr int kMaxMemoryMb = 1 << 20;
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
  bool quiet = false;        ///< --quiet: no progress lines
  bool miss_robust = false;  ///< --miss-robust: plan only with miss-robust legs
  bool recovery = false;     ///< --recovery: a certified recovery from every leg's timeout region
};

std::string node_id(const motion::Scene& scene, int i) { return i < 0 ? "start" : scene.landmark(i).id; }

/// The plan as plan.json holds it, with the map file and the parameters it was made with.
io::PlanFile plan_file(const motion::Scene& scene, const planning::Plan& plan, const PlanCliOptions& o) {
  io::PlanFile f = planning::plan_file(scene, plan, o.method);
  f.map_file = o.map;
  f.parameters = {o.heading_cell_deg,   o.k,
                  scene.tol_m(),        o.margin_m,
                  o.relocation_error_m, static_cast<long long>(o.memory_mb),
                  o.full_graph,         scene.map().motion.current_mps};
  f.parameters.miss_robust = o.miss_robust;
  return f;
}

/// Legs whose relocation may miss their departure point by more than the clearance: the
/// relocation error, plus the departure landmark's position error (the sonar fix measures the
/// vehicle from where the landmark truly is). Those dives are not certified: say so by leg.
void warn_relocations(const motion::Scene& scene, const planning::Plan& plan, double relocation_error_m) {
  std::fflush(stdout);  // after the table
  for (const planning::Leg& leg : plan.legs) {
    if (leg.from < 0) continue;
    const double e = scene.landmark(leg.from).position_error_m;
    if (relocation_error_m + e <= leg.clearance_m) continue;
    const std::string name = node_id(scene, leg.from) + " -> " + node_id(scene, leg.to);
    if (e >= leg.clearance_m)
      std::fprintf(
          stderr,
          "revisit: warning: leg %s cannot be relocated with certainty: its clearance is %s m but %s's "
          "position error is %s m (the sonar fix places the vehicle from where the landmark truly "
          "is); the legs are certified, a dive through this one is not\n",
          name.c_str(), fixed(leg.clearance_m, 3).c_str(), node_id(scene, leg.from).c_str(),
          fixed(e, 3).c_str());
    else
      std::fprintf(
          stderr,
          "revisit: warning: leg %s needs a relocation within %s m%s; --relocation-error-m is %s: a "
          "dive through this leg is not certified (plan with a smaller --relocation-error-m, or "
          "relocate more precisely)\n",
          name.c_str(), fixed(leg.clearance_m - e, 3).c_str(),
          e > 0 ? (" (its clearance less " + node_id(scene, leg.from) + "'s position error)").c_str() : "",
          fixed(relocation_error_m, 3).c_str());
  }
}

void print_table(const motion::Scene& scene, const planning::Plan& plan) {
  std::printf("%-8s %-8s %12s %14s %12s %19s %19s  %s\n", "from", "to", "heading_deg", "departure_m2",
              "clearance_m", "distance_m", "duration_s", "miss_robust");
  int robust = 0;
  for (const planning::Leg& leg : plan.legs) {
    robust += leg.miss_robust;
    std::printf("%-8s %-8s %12.2f %14.3f %12s %8.1f .. %7.1f %8.1f .. %7.1f  %s\n",
                node_id(scene, leg.from).c_str(), node_id(scene, leg.to).c_str(), leg.heading_deg,
                leg.departure_area_m2, leg.from < 0 ? "-" : fixed(leg.clearance_m, 3).c_str(),
                leg.distance_m[0], leg.distance_m[1], leg.duration_s[0], leg.duration_s[1],
                leg.miss_robust ? "yes" : ("no (a miss may detect " + leg.miss_risk + ")").c_str());
  }
  std::printf(
      "%d of %zu legs are miss-robust (a missed goal then ends in a timeout, never in a wrong "
      "association)\n",
      robust, plan.legs.size());
  if (plan.tour.size() > 1) {
    std::string tour;
    for (int t : plan.tour) tour += (tour.empty() ? "" : " -> ") + scene.landmark(t).id;
    std::printf("tour: start -> %s\n", tour.c_str());
  }
  std::printf("total cost %.1f m over %zu legs (%d of %d candidate edges evaluated)\n", plan.cost_m,
              plan.legs.size(), plan.evaluated_edges, plan.candidate_edges);
}

Vec2 node_point(const motion::Scene& scene, int i) {
  return i < 0 ? scene.map().start.shape.front() : centroid(scene.landmark(i).shape);
}

/// The launch region's parts as features of layer "launch".
void add_launch_features(io::FeatureCollection& layers, const motion::Scene& scene,
                         const planning::LaunchRegion& r) {
  for (const planning::LaunchPart& p : r.parts)
    layers.add_polygon_set(p.written, {{"layer", "launch"},
                                       {"side", "inner"},
                                       {"landmark_id", scene.landmark(p.landmark).id},
                                       {"heading_deg", p.heading_deg},
                                       {"cost_m", std::round(p.cost_m * 1e3) / 1e3}});
}

/// Landmarks, obstacles and the start: the background of every map figure and layer file.
void add_map_features(io::FeatureCollection& layers, const motion::Scene& scene) {
  for (int i = 0; i < scene.landmark_count(); ++i)
    add_landmark_feature(layers, scene.landmark(i), scene.is_target(i) ? "target" : "landmark");
  for (const Obstacle& o : scene.map().obstacles)
    layers.add_polygon_set({PlainPolygon{o.polygon, {}}}, {{"layer", "obstacle"}, {"obstacle_id", o.id}});
  const Start& start = scene.map().start;
  if (start.is_point())
    layers.add_point(start.shape.front(), {{"layer", "start"}, {"radius_m", start.radius_m}});
  else
    layers.add_polygon_set({PlainPolygon{start.shape, {}}}, {{"layer", "start"}});
}

io::FeatureCollection plan_layers(const motion::Scene& scene, const planning::Plan& plan,
                                  const PlanCliOptions& o) {
  io::FeatureCollection layers;
  layers.set_name("plan " + scene.map().name);
  if (scene.map().origin) layers.set_origin(*scene.map().origin);
  layers.set_sensor(scene.map().sensor);
  add_map_features(layers, scene);
  for (int i = 0; i < scene.landmark_count(); ++i) {
    check_time_limit();  // an A2D per landmark: thousands of landmarks take seconds
    const Landmark& l = scene.landmark(i);
    const InOut<PolygonSet>& a2d = scene.sets().projection(i);
    for (const auto& [side, set] :
         {std::pair{"inner", &a2d.inner.get()}, std::pair{"outer", &a2d.outer.get()}})
      layers.add_polygon_set(geometry::to_plain(*set),
                             {{"layer", "a2d"}, {"side", side}, {"landmark_id", l.id}});
  }
  if (plan.launch) add_launch_features(layers, scene, *plan.launch);
  for (const planning::Leg& leg : plan.legs) {
    const io::Properties p{{"from", node_id(scene, leg.from)},
                           {"to", node_id(scene, leg.to)},
                           {"heading_deg", leg.heading_deg},
                           {"cell_deg", o.heading_cell_deg}};
    if (leg.from >= 0) {
      io::Properties d{{"layer", "departure"}, {"side", "inner"}};
      d.insert(d.end(), p.begin(), p.end());
      layers.add_polygon_set(leg.written_departure, d);
      // Where the relocation brings the vehicle, and the disk it may land in.
      io::Properties dp{{"layer", "departure_point"}, {"clearance_m", leg.clearance_m}};
      dp.insert(dp.end(), p.begin(), p.end());
      layers.add_point(leg.departure_point, dp);
    }
    // Where the vehicle may be at the leg's timeout (issue #28): an outer set.
    io::Properties tr{{"layer", "timeout_region"},
                      {"side", "outer"},
                      {"duration_max_s", leg.duration_s[1]},
                      {"miss_robust", leg.miss_robust ? "yes" : "no"}};
    tr.insert(tr.end(), p.begin(), p.end());
    layers.add_polygon_set(leg.written_timeout_region, tr);
    io::Properties l{{"layer", "leg"},
                     {"distance_min_m", leg.distance_m[0]},
                     {"distance_max_m", leg.distance_m[1]},
                     {"duration_min_s", leg.duration_s[0]},
                     {"duration_max_s", leg.duration_s[1]}};
    if (leg.from >= 0) {
      l.push_back({"departure_area_m2", leg.departure_area_m2});
      l.push_back({"clearance_m", leg.clearance_m});
    }
    l.insert(l.end(), p.begin(), p.end());
    layers.add_line({node_point(scene, leg.from), node_point(scene, leg.to)}, l);
  }
  if (o.full_graph)
    for (const planning::EdgeResult& e : plan.edges)
      if (e.valid) {
        const double theta = scene.grid().commanded_deg(e.cell).get_d();
        layers.add_line({node_point(scene, e.from), node_point(scene, e.to)},
                        {{"layer", "edge"},
                         {"from", node_id(scene, e.from)},
                         {"to", node_id(scene, e.to)},
                         {"heading_deg", heading_deg_from_internal_approx(theta)}});
      }
  return layers;
}

std::string plan_svg(const motion::Scene& scene, const planning::Plan& plan, const PlanCliOptions& o) {
  const Map& m = scene.map();
  std::vector<Box> boxes;
  for (int i = 0; i < scene.landmark_count(); ++i)
    boxes.push_back(*geometry::bounding_box(scene.sets().projection(i).outer));
  const Vec2 s = m.start.shape.front();
  boxes.push_back(Box::corners(s.x, s.y, s.x, s.y));
  io::SvgFigure fig(figure_box(boxes, 2), 900);
  fig.set_title("Plan on " + m.name + " (method " + std::to_string(o.method) + "): " +
                (plan.status == planning::PlanStatus::Found
                     ? std::to_string(plan.legs.size()) + " legs, " + fixed(plan.cost_m, 1) + " m"
                     : "no plan"));
  const io::Style ring = paint("none", "#9a9a9a", 0.5, 0);
  const io::Style contour = paint("none", "#2ca02c", 1.2, 0);
  const io::Style departure = paint("#2ca02c", "#1a661a", 0.8, 0.45);
  io::Style edge = paint("none", "#1f77b4", 0.8, 0);
  edge.stroke_opacity = 0.6;
  const io::Style leg = paint("none", "#d62728", 2.2, 0);
  const io::Style obstacle = paint("#8c6d46", "#5a3d1e", 0.8, 0.6);
  for (const Obstacle& ob : m.obstacles) fig.add_polygon_set({PlainPolygon{ob.polygon, {}}}, obstacle);
  for (int i = 0; i < scene.landmark_count(); ++i) {
    const Landmark& l = scene.landmark(i);
    if (l.is_point()) {
      fig.add_circle(l.shape.front(), m.sensor.range_min_m, ring);
      fig.add_circle(l.shape.front(), m.sensor.range_max_m, ring);
    } else {
      fig.add_polygon_set(geometry::to_plain(scene.sets().projection(i).outer), contour);
    }
  }
  for (const planning::EdgeResult& e : plan.edges)
    if (e.valid && o.full_graph) fig.add_arrow(node_point(scene, e.from), node_point(scene, e.to), edge, 6);
  const io::Style launch = paint("#ff7f0e", "#b35900", 0.8, 0.35);
  if (plan.launch) fig.add_polygon_set(plan.launch->outline, launch);
  for (const planning::Leg& l : plan.legs)
    if (l.from >= 0) fig.add_polygon_set(geometry::to_plain(l.departure), departure);
  for (const planning::Leg& l : plan.legs)
    fig.add_arrow(node_point(scene, l.from), node_point(scene, l.to), leg, 10);
  const io::Style clearance = paint("none", "#d400d4", 1.0, 0);
  for (const planning::Leg& l : plan.legs)
    if (l.from >= 0) {
      fig.add_circle(l.departure_point, l.clearance_m, clearance);
      fig.add_marker(l.departure_point, io::Marker::Dot, 4, "#d400d4");
    }
  for (int i = 0; i < scene.landmark_count(); ++i)
    draw_landmark(fig, scene.landmark(i), scene.is_target(i) ? "#d62728" : "#2ca02c", true);
  fig.add_marker(s, io::Marker::Triangle, 12, "#1f5fbf");
  fig.add_text(s, "start");
  fig.add_legend_entry(ring, "Rmin and Rmax circles of the point landmarks");
  if (!m.obstacles.empty()) fig.add_legend_entry(obstacle, "obstacles (never crossed)");
  fig.add_legend_entry(contour, "shape landmark's visibility contour (A2D outer)");
  if (o.full_graph) fig.add_legend_entry(edge, "valid edges (certified links)");
  if (plan.launch) fig.add_legend_entry(launch, "launch region (where a plan would exist)");
  fig.add_legend_entry(departure, "departure sets of the plan's legs");
  if (plan.legs.size() > 1) fig.add_legend_entry(clearance, "departure points and their clearance disks");
  fig.add_legend_entry(leg, "the plan");
  fig.add_scale_bar();
  return fig.to_string();
}

/// What plan and launch share: the Scene of the checked problem and the search options.
struct Search {
  std::unique_ptr<motion::Scene> scene;
  planning::PlanOptions options;
  std::shared_ptr<Progress> progress;  ///< the search's progress line (options.progress writes it)
};

/// The last progress report (for the message of a run stopped at --time-limit-s).
std::atomic<int> g_done{-1}, g_found{0};
std::string g_done_what = "edges evaluated", g_found_what = "valid";

/// Runs `work`, then ends the progress line; a run stopped at the time limit says how far it
/// got.
template <class F>
auto reporting_stop(Progress& progress, F&& work) {
  try {
    auto result = work();
    progress.finish();
    return result;
  } catch (const Stopped& stopped) {
    progress.finish();
    std::string far = g_done < 0 ? std::string(" during the first second of the search")
                                 : ": " + std::to_string(g_done.load()) + " " + g_done_what + " (" +
                                       std::to_string(g_found.load()) + " " + g_found_what + ") by then";
    throw Stopped(std::string(stopped.what()) + far);
  }
}

std::unique_ptr<Search> prepare(const PlanCliOptions& o) {
  start_time_limit(o.time_limit_s);
  auto s = std::make_unique<Search>();
  const Map map = with_current(io::read_map(o.map), o.current_mps);
  if (o.method != 1 && o.method != 2)
    throw Error("--method: must be 1 (leave while seeing) or 2 (turn on the spot)");
  if (o.threads < 0) throw Error("--threads: must be 0 (all cores) or a positive count");
  check_relocation_error_m(o.relocation_error_m);
  if (!(o.memory_mb >= kMinMemoryMb && o.memory_mb <= kMaxMemoryMb && o.memory_mb == std::floor(o.memory_mb)))
    throw Error("--memory-mb: must be a whole number of MiB from " + std::to_string(kMinMemoryMb) + " to " +
                std::to_string(kMaxMemoryMb) + " (got " + fixed(o.memory_mb) +
                "); below that the process itself and one edge's exact work do not fit");
  s->scene = std::make_unique<motion::Scene>(
      problem_of(map, {o.heading_cell_deg, o.tol_m, o.margin_m}, "--heading-cell-deg"));
  planning::PlanOptions& options = s->options;
  options.method =
      o.method == 2 ? motion::DepartureMethod::TurnOnTheSpot : motion::DepartureMethod::SeeWhileLeaving;
  options.k = o.k;
  options.threads = capped_threads(o.threads);
  options.full_graph = o.full_graph;
  options.relocation_error_m = o.relocation_error_m;
  options.in_order = o.in_order;
  options.memory_mb = static_cast<std::size_t>(o.memory_mb);
  options.miss_robust = o.miss_robust;
  s->progress = std::make_shared<Progress>(o.quiet);
  options.progress = [progress = s->progress](int evaluated, int valid, int candidates, double seconds) {
    g_done = evaluated, g_found = valid;
    // The search stops at the target, usually long before every candidate: an upper bound.
    progress->show("revisit: %d of at most %d candidate edges evaluated (%d valid), %.1f s", evaluated,
                   candidates, valid, seconds);
  };
  return s;
}

int run_plan(const PlanCliOptions& o) {
  // Before any output folder exists: a build without the viewer must not leave half a run.
  if (o.html && !viz::viewer_available()) throw Error(viz::viewer_missing_reason());
  const std::unique_ptr<Search> search = prepare(o);
  const motion::Scene& scene = *search->scene;
  const Map& map = scene.map();
  const planning::PlanOptions& options = search->options;
  io::OutputDir out(o.out, {"plan.json", "plan.svg", "plan.html", "layers.local.geojson", "layers.geojson",
                            "simulate.svg", "trajectories.local.geojson", "trajectories.geojson"});

  const auto started = std::chrono::steady_clock::now();
  const planning::Plan plan =
      reporting_stop(*search->progress, [&] { return planning::plan(scene, options); });
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

  io::PlanFile file = plan_file(scene, plan, o);
  if (o.recovery && file.found) {
    // Per leg, the planner from its timeout region (issue #28): a certified chain to the
    // target, or a certified none.
    for (std::size_t k = 0; k < plan.legs.size(); ++k) {
      if (scene.target_count() > 1) {
        file.legs[k].no_recovery =
            "not searched: recoveries are planned on maps with one target, not tours, for now";
        continue;
      }
      const planning::Recovery r = reporting_stop(*search->progress, [&] {
        return planning::recover(scene, plan.legs[k].written_timeout_region, options);
      });
      io::PlanLeg& leg = file.legs[k];
      if (r.plan.status == planning::PlanStatus::Found) {
        leg.recovery = planning::plan_file(*r.scene, r.plan, o.method).legs;
        leg.resumes_at = r.plan.tour.back();
      } else {
        leg.no_recovery = "from the timeout region (its convex hull as the start): " + r.plan.reason;
      }
    }
  }
  out.write("plan.json", io::plan_json(file, scene.map()));
  io::FeatureCollection layers;
  try {
    layers = plan_layers(scene, plan, o);
  } catch (const Stopped& stopped) {
    throw Stopped(std::string(stopped.what()) + " while drawing the layers, after the search (" +
                  (plan.status == planning::PlanStatus::Found ? "a plan was found" : "a certified no-plan") +
                  " in " + fixed(seconds, 1) + " s)");
  }
  const std::vector<std::string> layer_files = io::write_layers(out, "layers", layers, map.origin);
  out.write("plan.svg", plan_svg(scene, plan, o));
  if (o.html) {
    std::vector<viz::LayerFile> page{{layer_files.front(), layers.to_string()}};
    if (file.found) {
      // What the vehicle will do: the tracks of a few whole dives (simulate --dive).
      sim::DiveOptions dives;
      dives.dives = kPageDives;
      dives.kept_dives = kPageDives;
      page.push_back(
          {"dives.local.geojson", dive_layers(map, file, sim::simulate_dives(map, file, dives)).to_string()});
    }
    out.write("plan.html", viz::html_page("plan " + map.name, page));
  }
  out.commit();
  if (plan.status == planning::PlanStatus::Found) {
    print_table(scene, plan);
    if (o.recovery) {
      int covered = 0;
      for (std::size_t k = 0; k < file.legs.size(); ++k) {
        const io::PlanLeg& leg = file.legs[k];
        covered += !leg.recovery.empty();
        if (!leg.recovery.empty())
          std::printf("leg %zu recovery from its timeout region: %zu legs to %s\n", k, leg.recovery.size(),
                      node_id(scene, leg.resumes_at).c_str());
        else
          std::printf("leg %zu: no recovery from its timeout region: %s\n", k, leg.no_recovery.c_str());
      }
      std::printf("%d of %zu legs have a certified recovery from their timeout region\n", covered,
                  file.legs.size());
    }
    warn_relocations(scene, plan, o.relocation_error_m);
  } else {
    std::printf("no plan at this resolution: %s\n", plan.reason.c_str());
  }
  std::string written = out.final_path("plan.json").string();
  for (const std::string& f : layer_files) written += ", " + f;
  std::printf("planned in %.2f s; wrote %s, plan.svg%s\n", seconds, written.c_str(),
              o.html ? ", plan.html" : "");
  if (const double peak = peak_resident_mib(); peak > 0) {
    std::printf("peak memory %.0f MiB\n", peak);
    warn_memory_budget(peak, o.memory_mb);
  }
  if (plan.status != planning::PlanStatus::Found) return 1;
  // Validate the file just written, exactly as `revisit simulate MAP plan.json` would.
  if (o.simulate > 0)
    return simulate_plan_file(map, o.map, out.final_path("plan.json").string(), o.simulate, 1, o.out);
  return 0;
}

std::string launch_svg(const motion::Scene& scene, const planning::LaunchRegion& r) {
  const Map& m = scene.map();
  std::vector<Box> boxes;
  for (int i = 0; i < scene.landmark_count(); ++i) boxes.push_back(scene.bounds().launch_box(i));
  io::SvgFigure fig(figure_box(boxes, 2), 900);
  fig.set_title("Launch region on " + m.name + ": " + fixed(r.area_m2, 1) + " m2 in " +
                std::to_string(r.parts.size()) + " parts");
  const io::Style launch = paint("#ff7f0e", "#b35900", 0.8, 0.35);
  const io::Style obstacle = paint("#8c6d46", "#5a3d1e", 0.8, 0.6);
  for (const Obstacle& ob : m.obstacles) fig.add_polygon_set({PlainPolygon{ob.polygon, {}}}, obstacle);
  fig.add_polygon_set(r.outline, launch);  // the union: the parts overlap
  for (int i = 0; i < scene.landmark_count(); ++i)
    draw_landmark(fig, scene.landmark(i), scene.is_target(i) ? "#d62728" : "#2ca02c", true);
  const Vec2 s = m.start.shape.front();
  fig.add_marker(s, io::Marker::Triangle, 12, "#1f5fbf");
  fig.add_text(s, "start (of the map)");
  fig.add_legend_entry(launch, "launch region: a certified plan exists from every point");
  if (!m.obstacles.empty()) fig.add_legend_entry(obstacle, "obstacles (never crossed)");
  fig.add_scale_bar();
  return fig.to_string();
}

int run_launch(const PlanCliOptions& o) {
  const std::unique_ptr<Search> search = prepare(o);
  const motion::Scene& scene = *search->scene;
  planning::PlanOptions options = search->options;
  g_done_what = "first legs computed", g_found_what = "reach their landmark";
  options.progress = [progress = search->progress](int done, int found, int total, double seconds) {
    g_done = done, g_found = found;
    // Every first leg is computed: the time left is estimated from the rate so far.
    const double left = done > 0 ? seconds * (total - done) / done : 0;
    progress->show(
        "revisit: launch: %d of %d first legs computed (%d reach their landmark), %.1f s, about %.0f s left",
        done, total, found, seconds, left);
  };
  io::OutputDir out(o.out, {"launch.local.geojson", "launch.geojson", "launch.svg"});
  const auto started = std::chrono::steady_clock::now();
  const planning::LaunchRegion region =
      reporting_stop(*search->progress, [&] { return planning::launch_region(scene, options); });
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

  io::FeatureCollection layers;
  layers.set_name("launch " + scene.map().name);
  if (scene.map().origin) layers.set_origin(*scene.map().origin);
  add_map_features(layers, scene);
  add_launch_features(layers, scene, region);
  const std::vector<std::string> files = io::write_layers(out, "launch", layers, scene.map().origin);
  out.write("launch.svg", launch_svg(scene, region));
  out.commit();

  // Per first landmark: its headings, its cost to the target, the area of its parts.
  std::printf("%-28s %9s %10s %12s\n", "first landmark", "headings", "cost_m", "area_m2");
  for (std::size_t i = 0; i < region.parts.size();) {
    std::size_t j = i;
    std::vector<const PolygonSet*> sets;
    for (; j < region.parts.size() && region.parts[j].landmark == region.parts[i].landmark; ++j)
      sets.push_back(&region.parts[j].region.get());
    std::printf("%-28s %9zu %10.1f %12.1f\n", scene.landmark(region.parts[i].landmark).id.c_str(), j - i,
                region.parts[i].cost_m, geometry::area_approx(geometry::join_all(sets)));
    i = j;
  }
  std::printf(
      "launch region: %.1f m2 in %zu parts; %d landmarks (the target included) have a certified chain to the "
      "target (%d edges evaluated)\n",
      region.area_m2, region.parts.size(), region.reachable_landmarks, region.evaluated_edges);
  std::string written;
  for (const std::string& f : files) written += (written.empty() ? "" : ", ") + f;
  std::printf("computed in %.2f s; wrote %s, launch.svg\n", seconds, written.c_str());
  warn_memory_budget(peak_resident_mib(), o.memory_mb);
  if (region.parts.empty()) {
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
  sub->add_option("--threads", o.threads, "edge evaluations in parallel (0: all cores)")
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
  sub->add_flag("--recovery", o->recovery,
                "also plan, per leg, a certified recovery from its timeout region (the convex hull of where "
                "the vehicle may be when the leg times out) to the target, or say why there is none");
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
  sub->callback([&run, o] { run = [o] { return run_launch(*o); }; });
}

}  // namespace revisit::cli
