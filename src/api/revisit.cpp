// The front door (revisit/revisit.h): each call checks its request, builds its own Scene and
// runs the modules below under its own stop condition.
#include "revisit/revisit.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <thread>

#include "outputs.h"
#include "revisit/core/plain_geometry.h"
#include "revisit/core/units.h"
#include "revisit/geometry/polygon_ops.h"
#include "revisit/io/files/output.h"
#include "revisit/io/layers/figures.h"
#include "revisit/io/layers/geojson.h"
#include "revisit/io/map/map_reader.h"
#include "revisit/io/mission/moos.h"
#include "revisit/motion/leg.h"
#include "revisit/motion/problem.h"
#include "revisit/motion/scene.h"
#include "revisit/planning/plan_output.h"
#include "revisit/planning/planner.h"
#include "revisit/registration/registration.h"
#include "revisit/sim/dive.h"
#include "revisit/sim/simulate.h"

namespace revisit {
namespace {

using io::layers::fixed;

// memory_mb bounds: under 64 MiB the process (libraries, map, prototypes) barely fits.
constexpr double kMinMemoryMb = 64;
constexpr double kMaxMemoryMb = 1 << 20;

/// The files `revisit plan` and `revisit launch` may write: an earlier run's that this one does
/// not write are removed (a folder never mixes two runs).
const std::vector<std::string> kPlanFiles{"plan.json",
                                          "plan.svg",
                                          "plan.html",
                                          "layers.local.geojson",
                                          "layers.geojson",
                                          "simulate.svg",
                                          "trajectories.local.geojson",
                                          "trajectories.geojson"};
const std::vector<std::string> kLaunchFiles{"launch.local.geojson", "launch.geojson", "launch.svg",
                                            "launch.html"};

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

/// The map with the request's current (checked), if it gives one.
Map with_current(Map map, const std::optional<double>& current_mps) {
  if (!current_mps) return map;
  map.motion.current_mps = *current_mps;
  check_current_mps(map.motion);
  return map;
}

/// The library's error about the cell width, named as the request names it.
template <class F>
decltype(auto) naming_cell(const char* name, F&& f) {
  try {
    return f();
  } catch (const Error& e) {
    if (e.parameter() == "cell_deg") throw Error(Parameter{name}, e.detail());
    throw;
  }
}

motion::DepartureMethod departure_method(int method) {
  if (method != 1 && method != 2)
    throw Error(Parameter{"method"}, "must be 1 (leave while seeing) or 2 (turn on the spot)");
  return method == 2 ? motion::DepartureMethod::TurnOnTheSpot : motion::DepartureMethod::SeeWhileLeaving;
}

int worker_threads(int requested) {
  if (requested < 0) throw Error(Parameter{"threads"}, "must be 0 (all cores) or a positive count");
  const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  return std::min(requested, kMaxThreadsPerCore * cores);
}

StopCondition stop_condition(const Control& control) {
  if (!(control.time_limit_s >= 0 && std::isfinite(control.time_limit_s)))
    throw Error(Parameter{"time_limit_s"}, "must be a finite number of seconds >= 0 (got " +
                                               io::layers::shortest(control.time_limit_s) +
                                               "); give 0 for no limit");
  return StopCondition::after(control.time_limit_s, control.stop);
}

/// A checked plan or launch request: its Scene and the planner's options.
struct Search {
  std::unique_ptr<motion::Scene> scene;
  planning::PlanOptions options;
  /// The last progress report, for the message of a stopped search.
  Progress last{"", -1, 0, 0, 0};
};

std::unique_ptr<Search> prepare(const Map& map, const PlanRequest& r, const char* stage) {
  auto s = std::make_unique<Search>();
  const Map m = with_current(map, r.current_mps);
  planning::PlanOptions& o = s->options;
  o.method = departure_method(r.method);
  o.threads = worker_threads(r.threads);
  motion::check_relocation_error_m(r.relocation_error_m);
  if (!(r.recovery_turn_m >= 0 && r.recovery_turn_m <= io::plan::kMaxRecoveryTurn_m))
    throw Error(Parameter{"recovery_turn_m"},
                "must be a distance from 0 to " + std::to_string(io::plan::kMaxRecoveryTurn_m) +
                    " metres: how far the vehicle may move while it turns onto a recovery's first heading");
  if (r.recovery_turn_m > 0 && !r.recovery)
    throw Error(Parameter{"recovery_turn_m"}, "is only for recoveries: give recovery (--recovery) too");
  if (!(r.memory_mb >= kMinMemoryMb && r.memory_mb <= kMaxMemoryMb && r.memory_mb == std::floor(r.memory_mb)))
    throw Error(Parameter{"memory_mb"},
                "must be a whole number of MiB from 64 to " +
                    std::to_string(static_cast<long>(kMaxMemoryMb)) + " (got " + fixed(r.memory_mb) +
                    "); below that the process itself and one edge's exact work do not fit");
  s->scene = naming_cell("heading_cell_deg", [&] {
    return std::make_unique<motion::Scene>(motion::Problem(m, {r.heading_cell_deg, r.tol_m, r.margin_m}));
  });
  o.k = r.k;
  o.full_graph = r.full_graph;
  o.relocation_error_m = r.relocation_error_m;
  o.in_order = r.in_order;
  o.memory_mb = static_cast<std::size_t>(r.memory_mb);
  o.miss_robust = r.miss_robust;
  s->last.stage = stage;
  o.progress = [search = s.get(), &r](int done, int found, int total, double seconds) {
    search->last = {search->last.stage, done, found, total, seconds};
    if (r.control.progress) r.control.progress(search->last);
  };
  return s;
}

/// Runs `work`; a search stopped by its condition says how far it got.
template <class F>
auto reporting_stop(const Search& search, F&& work) {
  try {
    return work();
  } catch (const Stopped& stopped) {
    const Progress& p = search.last;
    const bool plan = p.stage == "edges";
    const std::string far =
        p.done < 0
            ? std::string(" during the first second of the search")
            : ": " + std::to_string(p.done) + (plan ? " edges evaluated (" : " first legs computed (") +
                  std::to_string(p.found) + (plan ? " valid" : " reach their landmark") + ") by then";
    throw Stopped(std::string(stopped.what()) + far);
  }
}

io::plan::PlanFile plan_file_of(const motion::Scene& scene, const planning::Plan& plan, const PlanRequest& r,
                                const Map& map) {
  io::plan::PlanFile f = planning::plan_file(scene, plan, r.method);
  f.map_file = r.map_file.value_or(map.source);
  f.parameters = {r.heading_cell_deg,   r.k,
                  scene.tol_m(),        r.margin_m,
                  r.relocation_error_m, static_cast<long long>(r.memory_mb),
                  r.full_graph,         scene.map().motion.current_mps};
  f.parameters.miss_robust = r.miss_robust;
  f.parameters.recovery_turn_m = r.recovery ? r.recovery_turn_m : 0;
  return f;
}

/// The map of a recovery that resumes the plan where a later leg starts (issue #28, item 2's
/// fallback): the same map, with that leg's departure landmark `resume` as the target and the
/// target a landmark like the others (a landmark of its own legs, as targets are).
Map resuming_map(const Map& map, int resume) {
  Map m = map;
  const Landmark goal = m.landmarks[static_cast<std::size_t>(resume)];
  m.landmarks.erase(m.landmarks.begin() + resume);
  m.landmarks.push_back(m.target());
  m.targets = {goal};
  return m;
}

/// `legs` written against `from` (Scene indices of that map), re-indexed into `to` by id.
void reindex(std::vector<io::plan::PlanLeg>& legs, const Map& from, const Map& to) {
  std::map<std::string, int> index;
  for (int i = 0; i < io::plan::landmark_count(to); ++i) index[io::plan::landmark_at(to, i).id] = i;
  for (io::plan::PlanLeg& l : legs) {
    if (l.from >= 0) l.from = index.at(io::plan::landmark_at(from, l.from).id);
    l.to = index.at(io::plan::landmark_at(from, l.to).id);
  }
}

/// Where a recovery may start: the written timeout region grown by `turn_m`, the turn onto the
/// recovery's first heading, as points whose convex hull holds it (planning::recover takes that
/// hull). Each vertex becomes the 16 vertices of a polygon around the disk of radius turn_m
/// about it (radius turn_m / cos(π/16), rounded up by a micrometre against the doubles'
/// rounding), and the hull of a set grown by a disk is the hull of its vertices grown by it.
PlainPolygonSet recovery_start(const PlainPolygonSet& timeout_region, double turn_m) {
  if (turn_m <= 0) return timeout_region;
  const double r = turn_m / std::cos(kPi / 16) + 1e-6;
  PlainPolygon points;
  for (const PlainPolygon& p : timeout_region)
    for (const Vec2& v : p.outer)
      for (int i = 0; i < 16; ++i)
        points.outer.push_back({v.x + r * std::cos(kPi * i / 8), v.y + r * std::sin(kPi * i / 8)});
  return {points};
}

/// Per leg, the planner from its timeout region (issue #28): a certified chain to the target;
/// failing that, one to the departure landmark of a later leg, where the plan resumes with the
/// relocation to that leg's departure point; failing both, a certified none.
void add_recoveries(io::plan::PlanFile& file, const Search& search, const planning::Plan& plan, int method) {
  const motion::Scene& scene = *search.scene;
  for (std::size_t k = 0; k < plan.legs.size(); ++k) {
    io::plan::PlanLeg& leg = file.legs[k];
    if (scene.target_count() > 1) {
      leg.no_recovery = "not searched: recoveries are planned on maps with one target, not tours, for now";
      continue;
    }
    const PlainPolygonSet region =
        recovery_start(plan.legs[k].written_timeout_region, file.parameters.recovery_turn_m);
    const planning::Recovery r =
        reporting_stop(search, [&] { return planning::recover(scene, region, search.options); });
    if (r.plan.status == planning::PlanStatus::Found) {
      leg.recovery = planning::plan_file(*r.scene, r.plan, method).legs;
      leg.resumes_at = r.plan.tour.back();
      continue;
    }
    leg.no_recovery = std::string("from the timeout region (") +
                      (file.parameters.recovery_turn_m > 0 ? "grown by the turn's recovery_turn_m, " : "") +
                      "its convex hull as the start): " + r.plan.reason;
    // The latest leg first: a recovery that resumes there leaves the least of the plan to fly.
    // A landmark the search above tried as a first goal is skipped: that first leg is the same
    // (the same goal among the same others), and had it been valid the plan's own legs from
    // there would have reached the target. So only landmarks beyond the hull's candidates (its
    // K nearest) can give a recovery that resumes.
    const auto tried = [&](int landmark) {
      return std::any_of(r.plan.edges.begin(), r.plan.edges.end(),
                         [&](const planning::EdgeResult& e) { return e.from < 0 && e.to == landmark; });
    };
    for (std::size_t j = plan.legs.size() - 1; j > k; --j) {
      const int resume = plan.legs[j].from;
      if (tried(resume)) continue;
      const motion::Scene resuming(
          motion::Problem(resuming_map(scene.map(), resume), scene.problem().resolution()));
      const planning::Recovery back =
          reporting_stop(search, [&] { return planning::recover(resuming, region, search.options); });
      if (back.plan.status != planning::PlanStatus::Found) continue;
      leg.recovery = planning::plan_file(*back.scene, back.plan, method).legs;
      reindex(leg.recovery, back.scene->map(), scene.map());
      leg.resumes_at = resume;
      leg.no_recovery.clear();
      break;
    }
    if (leg.recovery.empty() && k + 1 < plan.legs.size())
      leg.no_recovery += "; nor to the departure landmark of a later leg, to resume the plan there";
  }
}

/// The layer texts into a result, or a warning where the WGS-84 copy cannot be drawn.
void set_layers(const io::layers::FeatureCollection& layers, const std::optional<GeoOrigin>& origin,
                const char* stem, std::string& local, std::optional<std::string>& wgs84,
                std::vector<std::string>& warnings) {
  io::layers::LayerTexts t = io::layers::layer_texts(layers, origin);
  local = std::move(t.local);
  wgs84 = std::move(t.wgs84);
  if (!t.wgs84_refused.empty())
    warnings.push_back(std::string(stem) + ".geojson not written: " + t.wgs84_refused + " (the local layer " +
                       stem + ".local.geojson has every feature)");
}

/// Legs whose relocation may miss their departure point by more than the clearance: the
/// relocation error, plus the departure landmark's position error (the sonar fix measures the
/// vehicle from where the landmark truly is). Those dives are not certified: say so by leg.
void warn_relocations(const Map& map, const io::plan::PlanFile& plan, double relocation_error_m,
                      std::vector<std::string>& warnings) {
  for (const io::plan::PlanLeg& leg : plan.legs) {
    if (leg.from < 0 || !leg.relocation) continue;
    const double clearance = leg.relocation->clearance_m;
    const double e = io::plan::landmark_at(map, leg.from).position_error_m;
    if (relocation_error_m + e <= clearance) continue;
    const std::string from = io::plan::node_name(map, leg.from);
    const std::string name = from + " -> " + io::plan::node_name(map, leg.to);
    if (e >= clearance)
      warnings.push_back(
          "leg " + name + " cannot be relocated with certainty: its clearance is " + fixed(clearance, 3) +
          " m but " + from + "'s position error is " + fixed(e, 3) +
          " m (the sonar fix places the vehicle from where the landmark truly is); the legs are "
          "certified, a dive through this one is not");
    else
      warnings.push_back(
          "leg " + name + " needs a relocation within " + fixed(clearance - e, 3) + " m" +
          (e > 0 ? " (its clearance less " + from + "'s position error)" : std::string()) +
          "; relocation_error_m is " + fixed(relocation_error_m, 3) +
          ": a dive through this leg is not certified (plan with a smaller relocation error, or "
          "relocate more precisely)");
  }
}

InnerOuter inner_outer(const InnerSet& inner, const OuterSet& outer) {
  return {geometry::to_plain_inside(inner), geometry::to_plain_around(outer), geometry::area_approx(inner),
          geometry::area_approx(outer)};
}

std::vector<std::string> write_files(const std::string& out, const std::vector<std::string>& outputs,
                                     const std::vector<std::pair<std::string, std::string>>& files) {
  io::files::OutputDir dir(out, outputs);
  std::vector<std::string> written;
  for (const auto& [name, text] : files) {
    dir.write(name, text);
    written.push_back(dir.final_path(name).string());
  }
  dir.commit();
  return written;
}

}  // namespace

std::string version() { return kVersion; }

Map load_map(const std::string& path) { return io::map::read_map(path); }

Map load_map_json(const std::string& json_text, const std::string& source) {
  return io::map::parse_map(json_text, source);
}

PlanResult plan(const Map& map, const PlanRequest& request) {
  const StopScope stop(stop_condition(request.control));
  const auto started = std::chrono::steady_clock::now();
  const std::unique_ptr<Search> search = prepare(map, request, "edges");
  const motion::Scene& scene = *search->scene;
  const planning::Plan plan = reporting_stop(*search, [&] { return planning::plan(scene, search->options); });
  PlanResult result;
  result.seconds = seconds_since(started);
  result.file = plan_file_of(scene, plan, request, map);
  if (request.recovery && result.file.found) add_recoveries(result.file, *search, plan, request.method);
  result.json = io::plan::plan_json(result.file, scene.map());
  io::layers::FeatureCollection layers;
  try {
    layers = api::plan_layers(scene, plan, request.heading_cell_deg, request.full_graph);
  } catch (const Stopped& stopped) {
    throw Stopped(std::string(stopped.what()) + " while drawing the layers, after the search (" +
                  (result.file.found ? "a plan was found" : "a certified no-plan") + " in " +
                  fixed(result.seconds, 1) + " s)");
  }
  set_layers(layers, scene.map().origin, "layers", result.layers, result.layers_wgs84, result.warnings);
  result.svg = api::plan_svg(scene, plan, request.method, request.full_graph);
  if (result.file.found)
    warn_relocations(scene.map(), result.file, request.relocation_error_m, result.warnings);
  return result;
}

LaunchResult launch(const Map& map, const PlanRequest& request) {
  const StopScope stop(stop_condition(request.control));
  const auto started = std::chrono::steady_clock::now();
  const std::unique_ptr<Search> search = prepare(map, request, "first legs");
  const motion::Scene& scene = *search->scene;
  const planning::LaunchParts keep =
      request.launch_parts ? planning::LaunchParts::Every : planning::LaunchParts::ByLandmark;
  const planning::LaunchRegion region =
      reporting_stop(*search, [&] { return planning::launch_region(scene, search->options, keep); });
  LaunchResult result;
  result.seconds = seconds_since(started);
  result.region = region.written;
  for (const planning::LaunchLandmark& l : region.landmarks) {
    LaunchLandmark out{
        scene.landmark(l.landmark).id, static_cast<int>(l.cells.size()), {}, l.cost_m, l.area_m2, l.written};
    for (long k : l.cells) out.headings_deg.push_back(scene.problem().heading_deg(k));
    result.landmarks.push_back(std::move(out));
  }
  for (const planning::LaunchPart& p : region.parts)
    result.parts.push_back({scene.landmark(p.landmark).id, p.heading_deg, p.cost_m, p.written});
  result.area_m2 = region.area_m2;
  result.part_count = region.part_count;
  result.reachable_landmarks = region.reachable_landmarks;
  result.evaluated_edges = region.evaluated_edges;
  set_layers(api::launch_layers(scene, region), scene.map().origin, "launch", result.layers,
             result.layers_wgs84, result.warnings);
  result.svg = api::launch_svg(scene, region);
  return result;
}

LaunchAt launch_at(const Map& map, const Vec2& point, const PlanRequest& request) {
  if (!std::isfinite(point.x) || !std::isfinite(point.y))
    throw Error(Parameter{"at"}, "must be a finite point in local metres (got " +
                                     io::layers::shortest(point.x) + ", " + io::layers::shortest(point.y) +
                                     ")");
  if (map.is_tour())
    throw Error(map.source +
                ": targets: launch --at answers for a map with one \"target\", and this map is a "
                "tour; give a map with \"target\" (e.g. the tour's first target)");
  const StopScope stop(stop_condition(request.control));
  const auto started = std::chrono::steady_clock::now();
  Map from_there = map;
  from_there.start = Start{{point}, 0};
  const std::unique_ptr<Search> search = prepare(from_there, request, "edges");
  // The point's own answer: no launch region behind a no-plan (that is `launch` itself).
  search->options.explain_with_launch = false;
  const motion::Scene& scene = *search->scene;
  const planning::Plan plan = reporting_stop(*search, [&] { return planning::plan(scene, search->options); });
  LaunchAt at;
  at.point = point;
  at.seconds = seconds_since(started);
  at.found = plan.status == planning::PlanStatus::Found;
  if (!at.found) {
    at.reason = plan.reason;
    return at;
  }
  const planning::Leg& first = plan.legs.front();
  at.landmark_id = scene.landmark(first.to).id;
  at.heading_deg = first.heading_deg;
  at.cost_m = plan.cost_m;
  // The plan's cost is the sum of its legs' centroid distances: from the first landmark on,
  // the first leg's is left out (what the region's cost_m counts).
  const Vec2 a = point, b = centroid(scene.landmark(first.to).shape);
  at.chain_cost_m = std::max(0.0, plan.cost_m - std::hypot(b.x - a.x, b.y - a.y));
  at.legs = static_cast<int>(plan.legs.size());
  return at;
}

std::vector<std::pair<std::string, std::string>> plan_files(const PlanResult& result) {
  std::vector<std::pair<std::string, std::string>> files{{"plan.json", result.json},
                                                         {"layers.local.geojson", result.layers}};
  if (result.layers_wgs84) files.emplace_back("layers.geojson", *result.layers_wgs84);
  files.emplace_back("plan.svg", result.svg);
  return files;
}

std::vector<std::pair<std::string, std::string>> launch_files(const LaunchResult& result) {
  std::vector<std::pair<std::string, std::string>> files{{"launch.local.geojson", result.layers}};
  if (result.layers_wgs84) files.emplace_back("launch.geojson", *result.layers_wgs84);
  files.emplace_back("launch.svg", result.svg);
  return files;
}

const std::vector<std::string>& plan_outputs() { return kPlanFiles; }
const std::vector<std::string>& launch_outputs() { return kLaunchFiles; }

std::vector<std::string> write_plan(const PlanResult& result, const std::string& out,
                                    const std::vector<std::pair<std::string, std::string>>& extra) {
  std::vector<std::pair<std::string, std::string>> files = plan_files(result);
  files.insert(files.end(), extra.begin(), extra.end());
  return write_files(out, kPlanFiles, files);
}

std::vector<std::string> write_launch(const LaunchResult& result, const std::string& out) {
  return write_files(out, kLaunchFiles, launch_files(result));
}

PlanFile read_plan_json(const std::string& json_text, const Map& map, const std::string& source) {
  return io::plan::parse_plan(json_text, source, map);
}

RegmapResult regmap(const Map& map, const RegmapRequest& r) {
  const Landmark& landmark = map.landmark(r.landmark);
  const double tol_m = r.tol_m.value_or(motion::default_tol_m(map.sensor));
  motion::check_tol_m(tol_m);
  motion::check_margin_m(r.margin_m);
  const mpq_class theta = internal_angle_deg(r.heading_deg);
  const mpq_class w = motion::exact_cell_width(r.cell_deg);
  const registration::HeadingCell cell{theta - w / 2, theta + w / 2};
  const auto slice = registration::registration_slice(map.sensor, landmark, cell, tol_m, r.margin_m);
  const auto a2d = registration::projection_2d(map.sensor, landmark, tol_m, r.margin_m);
  return {inner_outer(slice.inner, slice.outer), inner_outer(a2d.inner, a2d.outer)};
}

BackprojectResult backproject(const Map& map, const BackprojectRequest& r) {
  motion::check_relocation_error_m(r.relocation_error_m);
  const motion::Scene scene(motion::Problem(map, {r.cell_deg, r.tol_m, r.margin_m}));
  const int to = scene.index_of(r.to);
  std::optional<int> from;
  if (r.from) from = scene.index_of(*r.from);
  if (from && *from == to) throw Error(Parameter{"from"}, "names the same landmark as to, '" + r.to + "'");
  motion::LegQuery q;
  q.from = from;
  q.to = to;
  q.cell = scene.grid().nearest_cell(internal_angle_deg(r.heading_deg));
  q.method = departure_method(r.method);
  q.relocation_error_m = r.relocation_error_m;
  const motion::LegLayers leg = motion::leg_layers(scene, q);
  BackprojectResult b;
  b.heading_deg = heading_deg_from_internal(scene.grid().commanded_deg(q.cell));
  b.back = geometry::to_plain_inside(leg.back);
  b.wback = geometry::to_plain_around(leg.wback);
  b.backf = geometry::to_plain_inside(leg.backf);
  b.backf_area_m2 = geometry::area_approx(leg.backf);
  if (from) {
    b.departure = geometry::to_plain_inside(leg.departure);
    b.departure_area_m2 = geometry::area_approx(leg.departure);
  }
  b.start_inside = leg.start_inside;
  for (int i : leg.forbidden_landmarks) b.forbidden_landmarks.push_back(scene.landmark(i).id);
  return b;
}

namespace {

/// The water of a simulation: the request's, else the plan's current.
double water_mps(const Map& map, const PlanFile& plan, const std::optional<double>& current_mps) {
  Motion m = map.motion;
  m.current_mps = current_mps.value_or(plan.parameters.current_mps);
  check_current_mps(m);
  return m.current_mps;
}

void check_found(const PlanFile& plan) {
  if (!plan.found)
    throw Error("the plan holds no plan (status no_plan: " + plan.reason + "): nothing to fly; plan again");
}

}  // namespace

SimulateResult simulate(const Map& map, const PlanFile& plan, const SimulateRequest& r) {
  check_found(plan);
  if (r.samples < 1 || r.samples > 1000000) throw Error(Parameter{"samples"}, "must be in [1, 1000000]");
  sim::SimOptions o;
  o.samples = r.samples;
  o.seed = r.seed;
  o.current_mps = water_mps(map, plan, r.current_mps);
  const sim::SimReport report = sim::simulate(map, plan, o);
  SimulateResult result;
  for (const sim::LegReport& l : report.legs) {
    result.legs.push_back({io::plan::node_name(map, l.from), io::plan::node_name(map, l.to), l.heading_deg,
                           l.trajectories, l.failures, l.failures < l.trajectories ? l.min_detection_m : 0,
                           l.max_detection_m});
    result.failures += l.failures;
  }
  return result;
}

DiveResult simulate_dives(const Map& map, const PlanFile& plan, const DiveRequest& r) {
  check_found(plan);
  if (r.dives < 1 || r.dives > 10000000) throw Error(Parameter{"dives"}, "must be in [1, 10000000]");
  if (!(r.miss_rate >= 0 && r.miss_rate < 1))
    throw Error(Parameter{"miss_rate"}, "must be a probability in [0, 1)");
  sim::DiveOptions o;
  o.dives = r.dives;
  o.seed = r.seed;
  o.current_mps = water_mps(map, plan, r.current_mps);
  o.miss_rate = r.miss_rate;
  o.kept_dives = 0;
  const sim::DiveReport report = sim::simulate_dives(map, plan, o);
  return {report.dives, report.failed, report.misses};
}

std::vector<std::pair<std::string, std::string>> export_mission(const Map& map, const PlanFile& plan,
                                                                const ExportRequest& r) {
  check_found(plan);
  io::mission::MissionOptions options;
  options.speed_mps = r.speed_mps.value_or(map.motion.speed_mps);
  options.depth_m = r.depth_m;
  options.turn_s = r.turn_s;
  options.lead_in_m = r.lead_in_m;
  options.dive_timeout_s = r.dive_timeout_s;
  const io::mission::Mission mission = io::mission::make_mission(map, plan, r.plan_source, options);
  const std::string bhv = export_outputs(map).front();
  return {{bhv, io::mission::moos_behaviour_file(mission)},
          {"mission.md", io::mission::operator_sheet(mission, bhv)}};
}

std::vector<std::string> export_outputs(const Map& map) {
  return {(map.name.empty() ? std::string("mission") : map.name) + ".bhv", "mission.md"};
}

}  // namespace revisit
