// revisit plan: a certified plan to revisit the target (paper §IV-D-2 and §V, Fig. 8).
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>

#include "commands.h"
#include "common.h"
#include "revisit/core/error.h"
#include "revisit/geometry/polygon_ops.h"
#include "revisit/io/map_reader.h"
#include "revisit/io/output.h"
#include "revisit/planning/planner.h"
#include "revisit/viz/html_page.h"

namespace revisit::cli {
namespace {

// --memory-mb bounds: under 64 MiB the process (libraries, map, prototypes) barely fits.
constexpr int kMinMemoryMb = 64;
constexpr int kMaxMemoryMb = 1 << 20;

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
  double tol_m = 0.01;
  double margin_m = kDefaultMargin_m;
  int threads = 0;
  double memory_mb = 2048;  ///< the caches' memory budget, MiB (a whole number)
  bool full_graph = false;
  double relocation_error_m = 0;
  int simulate = 0;  ///< trajectories per leg to simulate the plan with (0: none)
  /// Also write plan.html, the layers in the browser viewer (viz/).
  bool html = false;
};

nlohmann::json multipolygon(const PlainPolygonSet& set) {
  nlohmann::json coordinates = nlohmann::json::array();
  auto ring = [](const std::vector<Vec2>& r) {
    nlohmann::json j = nlohmann::json::array();
    for (const Vec2& v : r) j.push_back({v.x, v.y});
    if (!r.empty()) j.push_back({r.front().x, r.front().y});  // GeoJSON rings are closed
    return j;
  };
  for (const PlainPolygon& p : set) {
    nlohmann::json poly = nlohmann::json::array({ring(p.outer)});
    for (const auto& h : p.holes) poly.push_back(ring(h));
    coordinates.push_back(poly);
  }
  return {{"type", "MultiPolygon"}, {"coordinates", coordinates}};
}

std::string node_id(const motion::Scene& scene, int i) { return i < 0 ? "start" : scene.landmark(i).id; }

/// The start leg's departure: the start set, or the start point.
nlohmann::json start_geometry(const motion::Scene& scene) {
  if (!scene.start_outer().is_empty()) return multipolygon(geometry::to_plain(scene.start_outer()));
  const Vec2 s = scene.map().start.shape.front();
  return {{"type", "Point"}, {"coordinates", {s.x, s.y}}};
}

std::string plan_json(const motion::Scene& scene, const planning::Plan& plan, const PlanCliOptions& o) {
  const Map& m = scene.map();
  nlohmann::json j;
  j["status"] = plan.status == planning::PlanStatus::Found ? "found" : "no_plan";
  if (plan.status != planning::PlanStatus::Found) j["reason"] = plan.reason;
  j["method"] = o.method;
  j["map"] = {{"name", m.name}, {"file", o.map}};
  nlohmann::json motion = {{"heading_error_deg", m.motion.heading_error_deg},
                           {"speed_mps", m.motion.speed_mps},
                           {"speed_error", m.motion.speed_error}};
  if (m.motion.max_leg_length_m) motion["max_leg_length_m"] = *m.motion.max_leg_length_m;
  j["parameters"] = {{"heading_cell_deg", o.heading_cell_deg},
                     {"k", o.k},
                     {"tol_m", o.tol_m},
                     {"margin_m", o.margin_m},
                     {"relocation_error_m", o.relocation_error_m},
                     {"memory_mb", static_cast<long long>(o.memory_mb)},
                     {"full_graph", o.full_graph},
                     {"sensor",
                      {{"range_min_m", m.sensor.range_min_m},
                       {"range_max_m", m.sensor.range_max_m},
                       {"half_aperture_deg", m.sensor.half_aperture_deg}}},
                     {"motion", motion}};
  nlohmann::json legs = nlohmann::json::array();
  for (const planning::Leg& leg : plan.legs) {
    legs.push_back({{"from", node_id(scene, leg.from)},
                    {"to", node_id(scene, leg.to)},
                    {"heading_deg", leg.heading_deg},
                    {"departure", leg.from < 0 ? start_geometry(scene) : multipolygon(leg.written_departure)},
                    {"departure_area_m2", leg.departure_area_m2},
                    {"distance_m", {leg.distance_m[0], leg.distance_m[1]}},
                    {"duration_s", {leg.duration_s[0], leg.duration_s[1]}}});
  }
  j["legs"] = legs;
  j["cost_m"] = plan.cost_m;
  j["edges"] = {{"candidate", plan.candidate_edges}, {"evaluated", plan.evaluated_edges}};
  return j.dump(2) + "\n";
}

void print_table(const motion::Scene& scene, const planning::Plan& plan) {
  std::printf("%-8s %-8s %12s %14s %19s %19s\n", "from", "to", "heading_deg", "departure_m2", "distance_m",
              "duration_s");
  for (const planning::Leg& leg : plan.legs)
    std::printf("%-8s %-8s %12.2f %14.3f %8.1f .. %7.1f %8.1f .. %7.1f\n", node_id(scene, leg.from).c_str(),
                node_id(scene, leg.to).c_str(), leg.heading_deg, leg.departure_area_m2, leg.distance_m[0],
                leg.distance_m[1], leg.duration_s[0], leg.duration_s[1]);
  std::printf("total cost %.1f m over %zu legs (%d of %d candidate edges evaluated)\n", plan.cost_m,
              plan.legs.size(), plan.evaluated_edges, plan.candidate_edges);
}

Vec2 node_point(const motion::Scene& scene, int i) {
  return i < 0 ? scene.map().start.shape.front() : planning::centroid(scene.landmark(i));
}

io::FeatureCollection plan_layers(const motion::Scene& scene, const planning::Plan& plan, const PlanCliOptions& o) {
  io::FeatureCollection layers;
  layers.set_name("plan " + scene.map().name);
  if (scene.map().origin) layers.set_origin(*scene.map().origin);
  for (int i = 0; i < scene.landmark_count(); ++i) {
    const Landmark& l = scene.landmark(i);
    add_landmark_feature(layers, l, i == scene.target_index() ? "target" : "landmark");
    for (const auto& [side, set] : {std::pair{"inner", &scene.projection(i).inner}, std::pair{"outer", &scene.projection(i).outer}})
      layers.add_polygon_set(geometry::to_plain(*set), {{"layer", "a2d"}, {"side", side}, {"landmark_id", l.id}});
  }
  for (const Obstacle& o : scene.map().obstacles)
    layers.add_polygon_set({PlainPolygon{o.polygon, {}}}, {{"layer", "obstacle"}, {"obstacle_id", o.id}});
  const Start& start = scene.map().start;
  if (start.is_point()) layers.add_point(start.shape.front(), {{"layer", "start"}, {"radius_m", start.radius_m}});
  else layers.add_polygon_set({PlainPolygon{start.shape, {}}}, {{"layer", "start"}});
  for (const planning::Leg& leg : plan.legs) {
    const io::Properties p{{"from", node_id(scene, leg.from)}, {"to", node_id(scene, leg.to)},
                           {"heading_deg", leg.heading_deg}, {"cell_deg", o.heading_cell_deg}};
    if (leg.from >= 0) {
      io::Properties d{{"layer", "departure"}, {"side", "inner"}};
      d.insert(d.end(), p.begin(), p.end());
      layers.add_polygon_set(leg.written_departure, d);
    }
    io::Properties l{{"layer", "leg"}};
    l.insert(l.end(), p.begin(), p.end());
    layers.add_line({node_point(scene, leg.from), node_point(scene, leg.to)}, l);
  }
  if (o.full_graph)
    for (const planning::EdgeResult& e : plan.edges)
      if (e.valid) {
        const double theta = scene.grid().commanded_deg(e.cell).get_d();
        layers.add_line({node_point(scene, e.from), node_point(scene, e.to)},
                        {{"layer", "edge"}, {"from", node_id(scene, e.from)}, {"to", node_id(scene, e.to)},
                         {"heading_deg", std::fmod(std::fmod(90 - theta, 360) + 360, 360)}});
      }
  return layers;
}

std::string plan_svg(const motion::Scene& scene, const planning::Plan& plan, const PlanCliOptions& o) {
  const Map& m = scene.map();
  std::vector<std::array<double, 4>> boxes;
  for (int i = 0; i < scene.landmark_count(); ++i) boxes.push_back(*geometry::bounding_box(scene.projection(i).outer));
  const Vec2 s = m.start.shape.front();
  boxes.push_back({s.x, s.y, s.x, s.y});
  io::SvgFigure fig(figure_box(boxes, 2), 900);
  fig.set_title("Plan on " + m.name + " (method " + std::to_string(o.method) + "): " +
                (plan.status == planning::PlanStatus::Found ? std::to_string(plan.legs.size()) + " legs, " +
                                                                  fixed(plan.cost_m, 1) + " m"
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
      fig.add_polygon_set(geometry::to_plain(scene.projection(i).outer), contour);
    }
  }
  for (const planning::EdgeResult& e : plan.edges)
    if (e.valid && o.full_graph) fig.add_arrow(node_point(scene, e.from), node_point(scene, e.to), edge, 6);
  for (const planning::Leg& l : plan.legs)
    if (l.from >= 0) fig.add_polygon_set(geometry::to_plain(l.departure), departure);
  for (const planning::Leg& l : plan.legs) fig.add_arrow(node_point(scene, l.from), node_point(scene, l.to), leg, 10);
  for (int i = 0; i < scene.landmark_count(); ++i)
    draw_landmark(fig, scene.landmark(i), i == scene.target_index() ? "#d62728" : "#2ca02c", true);
  fig.add_marker(s, io::Marker::Triangle, 12, "#1f5fbf");
  fig.add_text(s, "start");
  fig.add_legend_entry(ring, "Rmin and Rmax circles of the point landmarks");
  if (!m.obstacles.empty()) fig.add_legend_entry(obstacle, "obstacles (never crossed)");
  fig.add_legend_entry(contour, "shape landmark's visibility contour (A2D outer)");
  if (o.full_graph) fig.add_legend_entry(edge, "valid edges (certified links)");
  fig.add_legend_entry(departure, "departure sets of the plan's legs");
  fig.add_legend_entry(leg, "the plan");
  fig.add_scale_bar();
  return fig.to_string();
}

int run_plan(const PlanCliOptions& o) {
  const Map map = io::read_map(o.map);
  if (o.method != 1 && o.method != 2) throw Error("--method: must be 1 (leave while seeing) or 2 (turn on the spot)");
  if (o.threads < 0) throw Error("--threads: must be 0 (all cores) or a positive count");
  if (!(o.tol_m > 0 && o.tol_m < 1)) throw Error("--tol-m: must be in (0, 1) metres (got " + fixed(o.tol_m) + ")");
  if (!(o.relocation_error_m >= 0 && std::isfinite(o.relocation_error_m)))
    throw Error("--relocation-error-m: must be a non-negative number of metres");
  if (!(o.memory_mb >= kMinMemoryMb && o.memory_mb <= kMaxMemoryMb && o.memory_mb == std::floor(o.memory_mb)))
    throw Error("--memory-mb: must be a whole number of MiB from " + std::to_string(kMinMemoryMb) + " to " +
                std::to_string(kMaxMemoryMb) + " (got " + fixed(o.memory_mb) +
                "); below that the process itself and one edge's exact work do not fit");
  // Before any output folder exists: a build without the viewer must not leave half a run.
  if (o.html && !viz::viewer_available()) throw Error(viz::viewer_missing_reason());
  const motion::HeadingGrid grid(cell_width(o.heading_cell_deg, "--heading-cell-deg"), exact_deg(map.motion.heading_error_deg));
  motion::Scene scene(map, grid, o.tol_m, o.margin_m);
  io::OutputDir out(o.out);

  planning::PlanOptions options;
  options.method = o.method == 2 ? motion::DepartureMethod::TurnOnTheSpot : motion::DepartureMethod::SeeWhileLeaving;
  options.k = o.k;
  options.threads = o.threads;
  options.full_graph = o.full_graph;
  options.relocation_error_m = o.relocation_error_m;
  options.memory_mb = static_cast<std::size_t>(o.memory_mb);
  options.progress = [](int evaluated, int valid, double seconds) {
    std::fprintf(stderr, "\rrevisit: %d edges evaluated (%d valid), %.1f s", evaluated, valid, seconds);
  };
  const auto started = std::chrono::steady_clock::now();
  const planning::Plan plan = planning::plan(scene, options);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  if (seconds > 1) std::fprintf(stderr, "\n");

  out.write("plan.json", plan_json(scene, plan, o));
  const io::FeatureCollection layers = plan_layers(scene, plan, o);
  const std::vector<std::string> layer_files = io::write_layers(out, "layers", layers, map.origin);
  out.write("plan.svg", plan_svg(scene, plan, o));
  if (o.html)
    out.write("plan.html", viz::html_page("plan " + map.name, {{layer_files.front(), layers.to_string()}}));
  out.commit();
  if (plan.status == planning::PlanStatus::Found) {
    print_table(scene, plan);
  } else {
    std::printf("no plan at this resolution: %s\n", plan.reason.c_str());
  }
  std::string written = out.final_path("plan.json").string();
  for (const std::string& f : layer_files) written += ", " + f;
  std::printf("planned in %.2f s; wrote %s, plan.svg%s\n", seconds, written.c_str(),
              o.html ? ", plan.html" : "");
  if (const double peak = peak_resident_mib(); peak > 0) std::printf("peak memory %.0f MiB\n", peak);
  if (plan.status != planning::PlanStatus::Found) return 1;
  // Validate the file just written, exactly as `revisit simulate MAP plan.json` would.
  if (o.simulate > 0) return simulate_plan_file(map, o.map, out.final_path("plan.json").string(), o.simulate, 1, o.out);
  return 0;
}

}  // namespace

void add_plan(CLI::App& app, Runner& run) {
  auto o = std::make_shared<PlanCliOptions>();
  CLI::App* sub = app.add_subcommand("plan", "A certified plan to revisit the map's target, or a certified no-plan");
  sub->add_option("map", o->map, "map file (JSON)")->required();
  sub->add_option("--method", o->method, "departure method: 1 leave while seeing, 2 turn on the spot")->capture_default_str();
  sub->add_option("--out", o->out, "output folder")->capture_default_str();
  sub->add_option("--heading-cell-deg", o->heading_cell_deg, "heading cell width, degrees (divides 360)")->capture_default_str();
  sub->add_option("--k", o->k, "candidate edges per landmark: the K nearest, plus the target")->capture_default_str();
  sub->add_option("--tol-m", o->tol_m, "arc tolerance, metres")->capture_default_str();
  add_margin_option(sub, o->margin_m);
  sub->add_option("--threads", o->threads, "edge evaluations in parallel (0: all cores)")->capture_default_str();
  sub->add_option("--memory-mb", o->memory_mb,
                  "memory budget, MiB: the caches of exact sets evict their least recently used entries to stay "
                  "within it (recomputed on demand, same plan)")
      ->capture_default_str();
  sub->add_flag("--full-graph", o->full_graph, "evaluate every candidate edge, each with a working heading (draws the graph like Fig. 8)");
  sub->add_option("--relocation-error-m", o->relocation_error_m, "relocation error radius, metres")->capture_default_str();
  sub->add_option("--simulate", o->simulate, "then simulate the plan: trajectories per leg (0: no simulation)")
      ->check(CLI::NonNegativeNumber);
  sub->add_flag("--html", o->html,
                "also write plan.html: the layers in the browser viewer, one self-contained page");
  sub->callback([&run, o] { run = [o] { return run_plan(*o); }; });
}

}  // namespace revisit::cli
