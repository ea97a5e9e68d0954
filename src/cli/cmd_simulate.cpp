// revisit simulate: Monte Carlo validation of a plan with the raw sensor model (DESIGN.md §5),
// drawn like the paper's Fig. 9. Also run by `revisit plan --simulate N`.
#include <algorithm>
#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>

#include "commands.h"
#include "common.h"
#include "revisit/core/error.h"
#include "revisit/core/units.h"
#include "revisit/io/files/output.h"
#include "revisit/io/map/map_reader.h"
#include "revisit/io/plan/plan_file.h"
#include "revisit/sim/dive.h"
#include "revisit/sim/simulate.h"

namespace revisit::cli {
namespace {

struct SimulateCliOptions {
  std::string map;
  std::string plan;
  int samples = 2000;
  std::uint64_t seed = 1;
  std::string out = "out/simulate";
  int leg = -1;  ///< replay one trajectory of this leg (with --point, --delta-deg)
  std::vector<double> point;
  double delta_deg = 0;
  std::optional<long> dives;  ///< --dive N: fly N whole dives (none: simulate the legs one by one)
  long first_dive = 0;
  bool switch_at_detection = false;
  std::optional<double> current_mps;      ///< --current-mps (nothing: the plan's)
  std::vector<double> current_xy;         ///< replay: the current met, m/s East and North
  std::optional<double> water_speed_mps;  ///< replay: the speed through the water
  double miss_rate = 0;                   ///< --miss-rate: each goal missed with this probability
};

/// The current a simulation meets: --current-mps, or the one the plan is certified for.
double water_current_mps(const Map& map, const io::plan::PlanFile& plan,
                         const std::optional<double>& current_mps) {
  const double c = current_mps.value_or(plan.parameters.current_mps);
  Motion motion = map.motion;
  motion.current_mps = c;
  naming_flags({{"current_mps", "--current-mps"}}, [&] { check_current_mps(motion); });
  return c;
}

std::string g17(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string leg_name(const Map& map, const io::plan::PlanLeg& leg) {
  return io::plan::node_name(map, leg.from) + " -> " + io::plan::node_name(map, leg.to);
}

Vec2 point_on(const sim::Trajectory& t, double s) {
  return {t.departure.x + s * std::cos(t.course_rad), t.departure.y + s * std::sin(t.course_rad)};
}

io::layers::FeatureCollection trajectory_layers(const Map& map, const io::plan::PlanFile& plan,
                                                const sim::SimReport& report) {
  io::layers::FeatureCollection layers;
  layers.set_name("simulate " + map.name);
  if (map.origin) layers.set_origin(*map.origin);
  for (const sim::LegReport& r : report.legs) {
    const io::plan::PlanLeg& leg = plan.legs[static_cast<std::size_t>(r.leg)];
    const std::string from = io::plan::node_name(map, leg.from), to = io::plan::node_name(map, leg.to);
    if (!leg.departure.empty())
      layers.add_polygon_set(leg.departure, {{"layer", "departure"},
                                             {"side", "inner"},
                                             {"from", from},
                                             {"to", to},
                                             {"heading_deg", leg.heading_deg}});
    for (const sim::Trajectory& t : r.all) {
      io::layers::Properties p{{"layer", "trajectory"},
                               {"from", from},
                               {"to", to},
                               {"label", t.ok() ? "ok" : "failure"},
                               {"heading_deg", leg.heading_deg},
                               {"delta_deg", t.delta_deg}};
      if (t.ok())
        p.push_back({"detection_m", t.detection_m});
      else
        p.push_back({"failure", t.detail});
      // A trajectory stopped at t = 0 (departure not seen) is drawn as a tiny stub.
      layers.add_line({t.departure, point_on(t, std::max(t.end_m, 1e-3))}, p);
    }
  }
  return layers;
}

std::string simulate_svg(const Map& map, const io::plan::PlanFile& plan, const sim::SimReport& report) {
  const sim::Sonar sonar = sim::sonar_of(map.sensor);
  std::vector<Box> boxes;
  auto grow = [&](const Vec2& v) { boxes.push_back(Box::corners(v.x, v.y, v.x, v.y)); };
  for (int i = 0; i < io::plan::landmark_count(map); ++i)
    for (const Vec2& v : io::plan::landmark_at(map, i).shape) grow(v);
  for (const Vec2& v : map.start.shape) grow(v);
  for (const sim::LegReport& r : report.legs)
    for (const sim::Trajectory& t : r.kept) grow(point_on(t, t.end_m));
  io::layers::SvgFigure fig(figure_box(boxes, map.sensor.range_max_m * 0.5), 900);
  fig.set_title("Simulation of the plan on " + map.name + " (method " + std::to_string(plan.method) +
                "): " + std::to_string(report.samples) + " trajectories per leg, " +
                std::to_string(report.failures()) + " failures");
  const io::layers::Style ring = paint("none", "#9a9a9a", 0.5, 0);
  const io::layers::Style obstacle = paint("#7f7f7f", "#404040", 0.8, 0.6);
  const io::layers::Style departure = paint("#2ca02c", "#1a661a", 0.8, 0.35);
  const io::layers::Style yellow = paint("none", "#e6b800", 1.0, 0);
  const io::layers::Style failure = paint("none", "#d62728", 1.8, 0);
  const io::layers::Style sector = paint("#1f5fbf", "#1f5fbf", 0.8, 0.10);
  const io::layers::Style magenta = paint("none", "#d400d4", 1.2, 0);
  for (int i = 0; i < io::plan::landmark_count(map); ++i) {
    const Landmark& l = io::plan::landmark_at(map, i);
    if (l.is_point()) {
      fig.add_circle(l.shape.front(), map.sensor.range_min_m, ring);
      fig.add_circle(l.shape.front(), map.sensor.range_max_m, ring);
    }
  }
  for (const Obstacle& o : map.obstacles) fig.add_polygon(o.polygon, obstacle);
  for (const io::plan::PlanLeg& leg : plan.legs)
    if (!leg.departure.empty()) fig.add_polygon_set(leg.departure, departure);
  for (std::size_t li = 0; li < report.legs.size(); ++li) {
    const sim::LegReport& r = report.legs[li];
    for (const sim::Trajectory& t : r.kept)
      fig.add_polyline({t.departure, point_on(t, t.end_m)}, t.ok() ? yellow : failure);
    // The relocation (visually guided, on the sonar fix) from each detection pose to the next
    // leg's departure point, in magenta.
    if (li + 1 < report.legs.size()) {
      if (const auto& next = plan.legs[li + 1].relocation)
        for (const sim::Trajectory& t : r.kept)
          if (t.ok()) fig.add_polyline({point_on(t, t.end_m), next->point}, magenta);
    }
  }
  for (const sim::LegReport& r : report.legs) {
    const double alpha = map.motion.heading_error_deg;
    for (const sim::Trajectory& t : r.kept) {
      if (!t.ok()) continue;
      const Vec2 pose = point_on(t, t.end_m);
      // The sector for the extreme heading errors only, or the figure drowns in blue.
      if (std::abs(std::abs(t.delta_deg) - alpha) < 1e-9)
        fig.add_polygon(sim::sector_outline(sonar, pose, t.heading_rad), sector);
      fig.add_marker(pose, io::layers::Marker::Dot, 4, "#1f5fbf");
    }
    for (std::size_t k = 0; k < r.departure_points.size(); ++k)
      fig.add_marker(r.departure_points[k], io::layers::Marker::Dot, 2.5, "#b30000");
  }
  for (int i = 0; i < io::plan::landmark_count(map); ++i)
    draw_landmark(fig, io::plan::landmark_at(map, i),
                  i >= static_cast<int>(map.landmarks.size()) ? "#d62728" : "#2ca02c", true);
  fig.add_marker(map.start.shape.front(), io::layers::Marker::Triangle, 12, "#1f5fbf");
  fig.add_text(map.start.shape.front(), "start");
  fig.add_legend_entry(departure, "departure sets of the legs");
  fig.add_legend_entry("#b30000", "departure points (vertices, edge midpoints, random)");
  fig.add_legend_entry(yellow, "uncertain trajectories (fans of heading error)");
  fig.add_legend_entry(sector, "pose and sonar sector at the goal's first detection");
  fig.add_legend_entry(magenta, "relocation to the next leg's departure point");
  if (report.failures() > 0) fig.add_legend_entry(failure, "failed trajectories");
  fig.add_legend_entry(ring, "Rmin and Rmax circles of the point landmarks");
  fig.add_scale_bar();
  return fig.to_string();
}

void print_report(const Map& map, const io::plan::PlanFile& plan, const sim::SimReport& report) {
  const double v = map.motion.speed_mps, ev = map.motion.speed_error;
  std::printf("%-4s %-8s %-8s %11s %12s %9s %23s %21s\n", "leg", "from", "to", "heading_deg", "trajectories",
              "failures", "first detection (m)", "duration (s)");
  for (const sim::LegReport& r : report.legs) {
    const io::plan::PlanLeg& leg = plan.legs[static_cast<std::size_t>(r.leg)];
    const bool any = std::isfinite(r.min_detection_m);
    std::printf("%-4d %-8s %-8s %11.2f %12ld %9ld %23s %21s\n", r.leg,
                io::plan::node_name(map, leg.from).c_str(), io::plan::node_name(map, leg.to).c_str(),
                leg.heading_deg, r.trajectories, r.failures,
                any ? (fixed(r.min_detection_m, 2) + " .. " + fixed(r.max_detection_m, 2)).c_str() : "-",
                any ? (fixed(r.min_detection_m / (v * (1 + ev)), 1) + " .. " +
                       fixed(r.max_detection_m / (v * (1 - ev)), 1))
                          .c_str()
                    : "-");
    if (r.outside_plan_bounds > 0)
      std::printf("     note: %ld detections outside the plan's distance_m [%s, %s]\n", r.outside_plan_bounds,
                  fixed(leg.distance_m[0], 2).c_str(), fixed(leg.distance_m[1], 2).c_str());
  }
}

void print_failures(const Map& map, const io::plan::PlanFile& plan, const sim::SimReport& report,
                    const std::string& map_path, const std::string& plan_path) {
  for (const sim::LegReport& r : report.legs) {
    if (!r.first_failure) continue;
    const sim::Trajectory& t = *r.first_failure;
    const io::plan::PlanLeg& leg = plan.legs[static_cast<std::size_t>(r.leg)];
    std::printf("FAILURE seed %" PRIu64
                " leg %d (%s, heading %s deg): point (%s, %s), delta_deg %s: %s: %s\n",
                report.seed, r.leg, leg_name(map, leg).c_str(), g17(leg.heading_deg).c_str(),
                g17(t.departure.x).c_str(), g17(t.departure.y).c_str(), g17(t.delta_deg).c_str(),
                sim::outcome_name(t.outcome).c_str(), t.detail.c_str());
    const bool current = t.water.current_mps.x != 0 || t.water.current_mps.y != 0;
    const std::string water = current ? " --current-xy " + g17(t.water.current_mps.x) + " " +
                                            g17(t.water.current_mps.y) + " --water-speed-mps " +
                                            g17(t.water.speed_mps)
                                      : "";
    std::printf("  reproduce: revisit simulate %s %s --leg %d --point %s %s --delta-deg %s%s\n",
                map_path.c_str(), plan_path.c_str(), r.leg, g17(t.departure.x).c_str(),
                g17(t.departure.y).c_str(), g17(t.delta_deg).c_str(), water.c_str());
  }
}

int run_replay(const Map& map, const io::plan::PlanFile& plan, const SimulateCliOptions& o) {
  if (o.leg < 0 || o.leg >= static_cast<int>(plan.legs.size()))
    throw Error("--leg: the plan has legs 0 to " + std::to_string(static_cast<int>(plan.legs.size()) - 1));
  if (o.point.size() != 2 || !std::isfinite(o.point[0]) || !std::isfinite(o.point[1]))
    throw Error("--point: give the departure point as two numbers X Y (local metres)");
  const double alpha = map.motion.heading_error_deg;
  if (!(std::abs(o.delta_deg) <= alpha))
    throw Error("--delta-deg: must be within the compass error [-" + fixed(alpha) + ", " + fixed(alpha) +
                "] degrees");
  sim::Water water{o.water_speed_mps.value_or(map.motion.speed_mps), {0, 0}};
  if (!o.current_xy.empty()) {
    if (o.current_xy.size() != 2 || !std::isfinite(o.current_xy[0]) || !std::isfinite(o.current_xy[1]))
      throw Error("--current-xy: give the current as two numbers, m/s East and North");
    water.current_mps = {o.current_xy[0], o.current_xy[1]};
  }
  if (!(std::isfinite(water.speed_mps) && water.speed_mps > 0))
    throw Error("--water-speed-mps: must be a speed > 0, m/s");
  const sim::Trajectory t =
      sim::simulate_trajectory(map, plan, o.leg, {o.point[0], o.point[1]}, o.delta_deg, 64, water);
  const io::plan::PlanLeg& leg = plan.legs[static_cast<std::size_t>(o.leg)];
  std::printf("leg %d (%s), heading %s deg, delta %s deg, course %s deg (internal): %s%s%s\n", o.leg,
              leg_name(map, leg).c_str(), g17(leg.heading_deg).c_str(), g17(o.delta_deg).c_str(),
              g17(degrees(t.course_rad)).c_str(), sim::outcome_name(t.outcome).c_str(),
              t.ok() ? ", goal detected at " : ": ",
              t.ok() ? (fixed(t.detection_m, 6) + " m").c_str() : t.detail.c_str());
  return t.ok() ? 0 : 1;
}

int run_dives(const Map& map, const io::plan::PlanFile& plan, const SimulateCliOptions& o) {
  if (!plan.found) {
    std::printf("no plan to fly (%s): %s\n", o.plan.c_str(), plan.reason.c_str());
    return 1;
  }
  if (*o.dives < 1 || *o.dives > 10000000)
    throw Error("--dive: must be from 1 to 10000000 dives (got " + std::to_string(*o.dives) +
                "); use e.g. 1000");
  if (o.first_dive < 0) throw Error("--first-dive: must be a dive index >= 0");
  io::files::OutputDir out(o.out, {"dives.local.geojson", "dives.geojson"});
  sim::DiveOptions options;
  options.dives = *o.dives;
  options.seed = o.seed;
  options.first_dive = o.first_dive;
  options.switch_at_detection = o.switch_at_detection;
  options.current_mps = water_current_mps(map, plan, o.current_mps);
  if (!(o.miss_rate >= 0 && o.miss_rate <= 1))
    throw Error("--miss-rate: must be a probability in [0, 1] (got " + shortest(o.miss_rate) + "); e.g. 0.1");
  options.miss_rate = o.miss_rate;
  const auto started = std::chrono::steady_clock::now();
  const sim::DiveReport report = sim::simulate_dives(map, plan, options);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  io::layers::write_layers(out, "dives", dive_layers(map, plan, report), map.origin);
  out.commit();
  const char* rule = o.switch_at_detection ? "switching legs at the first detection (no relocation)"
                                           : "relocating to each leg's departure point";
  std::printf("%-4s %-8s %-8s %11s %12s %14s\n", "leg", "from", "to", "heading_deg", "clearance_m",
              "failed dives");
  for (std::size_t k = 0; k < plan.legs.size(); ++k) {
    const io::plan::PlanLeg& leg = plan.legs[k];
    std::printf("%-4zu %-8s %-8s %11.2f %12s %14ld\n", k, io::plan::node_name(map, leg.from).c_str(),
                io::plan::node_name(map, leg.to).c_str(), leg.heading_deg,
                leg.relocation ? fixed(leg.relocation->clearance_m, 3).c_str() : "-",
                report.failures_per_leg[k]);
  }
  if (const auto& f = report.first_failure) {
    const std::size_t k = static_cast<std::size_t>(f->failed_leg());
    const sim::FlownLeg& leg = f->legs.back();
    std::printf("FIRST FAILURE dive %ld (bias %s deg, speed factor %s) on leg %zu (%s): %s: %s\n", f->index,
                g17(f->bias_deg).c_str(), g17(f->speed_factor).c_str(), k,
                leg_name(map, plan.legs[k]).c_str(), sim::outcome_name(leg.outcome).c_str(),
                leg.detail.c_str());
    std::printf("  reproduce: revisit simulate %s %s --dive 1 --first-dive %ld --seed %" PRIu64 "%s\n",
                o.map.c_str(), o.plan.c_str(), f->index, report.seed,
                o.switch_at_detection ? " --switch-at-detection" : "");
  }
  std::printf("flew %ld dives in %.2f s (seed %" PRIu64
              ", %s): %ld succeeded, %ld failed (%.1f %%); wrote %s\n",
              report.dives, seconds, report.seed, rule, report.dives - report.failed, report.failed,
              100.0 * static_cast<double>(report.failed) / static_cast<double>(report.dives),
              out.final_path("dives.local.geojson").string().c_str());
  if (o.miss_rate <= 0) return report.failed == 0 ? 0 : 1;
  // With misses a dive may end short of the target: what matters is how.
  const auto share = [&](long n) {
    return fixed(100.0 * static_cast<double>(n) / static_cast<double>(report.dives), 1);
  };
  const long recovered = report.ended(sim::DiveEnd::Recovered);
  const long reached = report.ended(sim::DiveEnd::Reached) + recovered,
             aborted = report.ended(sim::DiveEnd::CertifiedAbort),
             wrong = report.ended(sim::DiveEnd::WrongAssociation),
             other = report.ended(sim::DiveEnd::OtherFailure);
  std::printf(
      "miss rate %s: %ld goals missed; %ld dives reached the target (%s %%; %ld through a recovery), %ld "
      "ended in a certified "
      "abort (timeout or a detection outside the goal's window: %s %%), %ld in a wrong association "
      "(%s %%), %ld in another failure (%s %%)\n",
      shortest(o.miss_rate).c_str(), report.misses, reached, share(reached).c_str(), recovered, aborted,
      share(aborted).c_str(), wrong, share(wrong).c_str(), other, share(other).c_str());
  return wrong == 0 && other == 0 ? 0 : 1;
}

int run_simulate(const SimulateCliOptions& o) {
  const Map map = io::map::read_map(o.map);
  if (o.samples < 1 || o.samples > 1000000)
    throw Error("--samples: must be in [1, 1000000] trajectories per leg (got " + std::to_string(o.samples) +
                "); each trajectory is simulated and drawn, and a million already bounds the failure rate "
                "to about 1e-6; use e.g. 2000");
  const io::plan::PlanFile plan = io::plan::read_plan(o.plan, map);
  if (o.dives || o.switch_at_detection || o.first_dive != 0 || o.miss_rate != 0) {
    if (o.leg >= 0 || !o.point.empty())
      throw Error("--dive: flies whole dives; --leg and --point replay one leg: give one or the other");
    if (!o.dives) throw Error("--switch-at-detection, --first-dive and --miss-rate go with --dive N");
    return run_dives(map, plan, o);
  }
  if (o.leg >= 0 || !o.point.empty()) return run_replay(map, plan, o);
  return simulate_plan_file(map, o.map, o.plan, o.samples, o.seed, o.out, o.current_mps);
}

}  // namespace

io::layers::FeatureCollection dive_layers(const Map& map, const io::plan::PlanFile& plan,
                                          const sim::DiveReport& report) {
  io::layers::FeatureCollection layers;
  layers.set_name("dives " + map.name);
  if (map.origin) layers.set_origin(*map.origin);
  layers.set_sensor(map.sensor);
  for (const sim::Dive& d : report.kept) {
    for (std::size_t k = 0; k < d.legs.size(); ++k) {
      const sim::FlownLeg& f = d.legs[k];
      const io::plan::PlanLeg& leg = plan.legs[k];
      const Vec2 end{f.departure.x + f.end_m * std::cos(f.course_rad),
                     f.departure.y + f.end_m * std::sin(f.course_rad)};
      io::layers::Properties p{{"layer", "track"},
                               {"dive", static_cast<double>(d.index)},
                               {"from", io::plan::node_name(map, leg.from)},
                               {"to", io::plan::node_name(map, leg.to)},
                               {"heading_deg", leg.heading_deg},
                               {"leg", static_cast<double>(k)},
                               {"speed_mps", map.motion.speed_mps * d.speed_factor},
                               {"bias_deg", d.bias_deg},
                               {"label", f.outcome == sim::Outcome::Ok ? "ok" : "failure"}};
      if (f.outcome != sim::Outcome::Ok) p.push_back({"failure", f.detail});
      layers.add_line({f.departure, end}, p);
      if (k + 1 < d.legs.size() && plan.legs[k + 1].relocation) {
        const Vec2 next = d.legs[k + 1].departure;
        if (next.x != end.x || next.y != end.y)
          layers.add_line({end, next}, {{"layer", "relocation"},
                                        {"dive", static_cast<double>(d.index)},
                                        {"to", io::plan::node_name(map, plan.legs[k + 1].from)}});
      }
    }
    // The recovery flown after a timeout (plan --recovery), one line per leg.
    for (std::size_t k = 0; k < d.recovery.size(); ++k) {
      const sim::FlownLeg& f = d.recovery[k];
      const io::plan::PlanLeg& leg = plan.legs[static_cast<std::size_t>(d.recovered_from)].recovery[k];
      const Vec2 end{f.departure.x + f.end_m * std::cos(f.course_rad),
                     f.departure.y + f.end_m * std::sin(f.course_rad)};
      io::layers::Properties p{{"layer", "recovery_track"},
                               {"dive", static_cast<double>(d.index)},
                               {"from", io::plan::node_name(map, leg.from)},
                               {"to", io::plan::node_name(map, leg.to)},
                               {"heading_deg", leg.heading_deg},
                               {"leg", static_cast<double>(d.recovered_from)},
                               {"recovery_leg", static_cast<double>(k)},
                               {"label", f.outcome == sim::Outcome::Ok ? "ok" : "failure"}};
      if (f.outcome != sim::Outcome::Ok) p.push_back({"failure", f.detail});
      layers.add_line({f.departure, end}, p);
    }
  }
  return layers;
}

int simulate_plan_file(const Map& map, const std::string& map_path, const std::string& plan_path, int samples,
                       std::uint64_t seed, const std::string& out_dir, std::optional<double> current_mps) {
  const io::plan::PlanFile plan = io::plan::read_plan(plan_path, map);
  if (!plan.found) {
    std::printf("no plan to simulate (%s): %s\n", plan_path.c_str(), plan.reason.c_str());
    return 1;
  }
  io::files::OutputDir out(out_dir, {"simulate.svg", "trajectories.local.geojson", "trajectories.geojson"});
  sim::SimOptions options;
  options.samples = samples;
  options.seed = seed;
  options.keep_all = true;
  options.current_mps = water_current_mps(map, plan, current_mps);
  const auto started = std::chrono::steady_clock::now();
  const sim::SimReport report = sim::simulate(map, plan, options);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  out.write("simulate.svg", simulate_svg(map, plan, report));
  io::layers::write_layers(out, "trajectories", trajectory_layers(map, plan, report), map.origin);
  out.commit();
  print_report(map, plan, report);
  print_failures(map, plan, report, map_path, plan_path);
  std::printf(
      "simulated %ld trajectories%s in %.2f s (seed %" PRIu64 "): %s; wrote %s, trajectories.local.geojson\n",
      static_cast<long>(report.samples) * static_cast<long>(report.legs.size()),
      options.current_mps > 0 ? (" in a current of " + shortest(options.current_mps) + " m/s").c_str() : "",
      seconds, seed,
      report.failures() == 0 ? "no failures" : (std::to_string(report.failures()) + " FAILURES").c_str(),
      out.final_path("simulate.svg").string().c_str());
  return report.failures() == 0 ? 0 : 1;
}

void add_simulate(CLI::App& app, Runner& run) {
  auto o = std::make_shared<SimulateCliOptions>();
  CLI::App* sub =
      app.add_subcommand("simulate", "Validate a plan by simulation with the raw sensor model (Fig. 9)");
  sub->add_option("map", o->map, "map file (JSON)")->required();
  sub->add_option("plan", o->plan, "plan.json written by `revisit plan`")->required();
  sub->add_option("--samples", o->samples, "trajectories per leg")->capture_default_str();
  // NonNegativeNumber before the conversion: "-1" would otherwise become 2^64 − 1.
  sub->add_option("--seed", o->seed, "random seed (departure points and heading errors), 0 … 2^64 − 1")
      ->check(CLI::Validator(
          [](std::string& s) {
            return !s.empty() && s[0] == '-'
                       ? "must be a whole number in [0, 2^64 - 1] (got " + s + "); give a seed >= 0"
                       : std::string();
          },
          "SEED"))
      ->capture_default_str();
  sub->add_option("--out", o->out, "output folder")->capture_default_str();
  sub->add_option("--leg", o->leg, "replay one trajectory of this leg (with --point and --delta-deg)");
  sub->add_option("--point", o->point, "replay: departure point X Y, local metres")->expected(2);
  sub->add_option("--delta-deg", o->delta_deg, "replay: heading error, degrees (counter-clockwise positive)");
  sub->add_option("--dive", o->dives,
                  "fly N whole dives from the start to the target, relocating to each leg's departure point");
  sub->add_option("--first-dive", o->first_dive,
                  "with --dive: the index of the first dive (to fly one again)");
  sub->add_option("--current-mps", o->current_mps,
                  "every trajectory meets a current of this magnitude, m/s, its direction spread over the "
                  "circle (default: the current the plan is certified for)");
  sub->add_option("--current-xy", o->current_xy, "replay: the current met, m/s East and North")->expected(2);
  sub->add_option("--water-speed-mps", o->water_speed_mps, "replay: the speed through the water, m/s");
  sub->add_option("--miss-rate", o->miss_rate,
                  "with --dive: each leg's goal is missed with this probability, independently; the leg runs "
                  "on to its timeout or another detection (exit 1 on any wrong association)")
      ->capture_default_str();
  sub->add_flag(
      "--switch-at-detection", o->switch_at_detection,
      "with --dive: the naive rule, turn to the next heading at the first detection (no relocation)");
  sub->callback([&run, o] { run = [o] { return run_simulate(*o); }; });
}

}  // namespace revisit::cli
