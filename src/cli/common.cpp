#include "common.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <limits>
#include <optional>
#include <thread>

#include "revisit/core/error.h"
#include "revisit/core/plain_geometry.h"
#include "revisit/core/time_limit.h"
#include "revisit/geometry/polygon_ops.h"
#include "revisit/sensor/visibility.h"

namespace revisit::cli {

std::string flag_of(const std::string& parameter) {
  // Library parameter (field or argument name) → the flag that sets it, in every command.
  static const std::pair<const char*, const char*> kFlags[] = {
      {"at", "--at"},
      {"cell_deg", "--cell-deg"},
      {"current_mps", "--current-mps"},
      {"depth_m", "--depth-m"},
      {"dives", "--dive"},
      {"dive_timeout_s", "--dive-timeout-s"},
      {"from", "--from"},
      {"heading_cell_deg", "--heading-cell-deg"},
      {"heading_deg", "--heading-deg"},
      {"in_order", "--in-order"},
      {"k", "--k"},
      {"kind", "--set"},
      {"landmark", "--landmark"},
      {"lead_in_m", "--lead-in-m"},
      {"margin_m", "--margin-m"},
      {"memory_mb", "--memory-mb"},
      {"method", "--method"},
      {"miss_rate", "--miss-rate"},
      {"recovery_turn_m", "--recovery-turn-m"},
      {"relocation_error_m", "--relocation-error-m"},
      {"samples", "--samples"},
      {"speed_mps", "--speed-mps"},
      {"target", "--target"},
      {"threads", "--threads"},
      {"time_limit_s", "--time-limit-s"},
      {"to", "--to"},
      {"tol_m", "--tol-m"},
      {"turn_s", "--turn-s"},
  };
  for (const auto& [name, flag] : kFlags)
    if (parameter == name) return flag;
  return parameter;
}

std::string user_message(const Error& e) {
  return e.parameter().empty() ? std::string(e.what()) : flag_of(e.parameter()) + ": " + e.detail();
}

PlainPolygonSet written(const InnerSet& set) { return geometry::to_plain_inside(set); }

PlainPolygonSet written(const OuterSet& set) { return geometry::to_plain_around(set); }

void add_margin_option(CLI::App* sub, double& margin_m) {
  sub->add_option(
         "--margin-m", margin_m,
         "how far inside its exact set every guarantee is read, metres (0 < m <= 0.5): the sonar's "
         "apex, forbidden shadows and obstacles are kept this far away, departure sets are eroded by it")
      ->capture_default_str();
}

void add_current_option(CLI::App* sub, std::optional<double>& current_mps) {
  sub->add_option("--current-mps", current_mps,
                  "largest current, m/s, of any direction and constant during a leg (default: the map's "
                  "motion.current_mps): the plan is certified for every such current");
}

Map with_current(Map map, const std::optional<double>& current_mps) {
  if (!current_mps) return map;
  map.motion.current_mps = *current_mps;
  naming_flags({{"current_mps", "--current-mps"}}, [&] { check_current_mps(map.motion); });
  return map;
}

mpq_class exact_deg(double deg) {
  if (!std::isfinite(deg)) throw Error("an angle is not a finite number of degrees");
  return mpq_class(deg);
}

Error flagged(const Error& e, const FlagNames& flags) {
  for (const auto& [parameter, flag] : flags)
    if (e.parameter() == parameter) return Error(flag + ": " + e.detail());
  return e;
}

mpq_class cell_width(double cell_deg, const std::string& flag) {
  return naming_flags({{"cell_deg", flag}}, [&] { return motion::exact_cell_width(cell_deg); });
}

motion::Problem problem_of(const Map& map, const motion::Resolution& resolution,
                           const std::string& cell_flag) {
  return naming_flags({{"cell_deg", cell_flag}}, [&] { return motion::Problem(map, resolution); });
}

void refuse_non_finite_flags(const CLI::App& app) {
  for (const CLI::App* sub : app.get_subcommands())
    for (const CLI::Option* option : sub->get_options()) {
      if (option->count() == 0 || option->get_type_name().find("FLOAT") == std::string::npos) continue;
      for (const std::string& value : option->results()) {
        const double v = std::strtod(value.c_str(), nullptr);
        if (std::isfinite(v)) continue;
        const std::string name = option->get_name(false, true);
        throw Error(name + ": must be a finite number (got " + value + "); give " +
                    (option->get_description().empty() ? std::string("a finite value")
                                                       : "a finite value: " + option->get_description()));
      }
    }
}

int capped_threads(int requested) {
  const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const int most = kMaxThreadsPerCore * cores;
  if (requested <= most) return requested;
  std::fprintf(stderr,
               "revisit: warning: --threads %d is more than %d per core (%d cores): using %d threads (more "
               "only add memory and switching)\n",
               requested, kMaxThreadsPerCore, cores, most);
  return most;
}

void warn_memory_budget(double peak_mib, double budget_mb) {
  if (!(peak_mib > budget_mb)) return;
  std::fprintf(
      stderr,
      "revisit: warning: the peak memory, %.0f MiB, was above --memory-mb %.0f: the budget bounds the "
      "caches of exact sets, and the process itself (libraries, the map, each thread's exact work) "
      "needed more; give a larger --memory-mb or fewer --threads to fit\n",
      peak_mib, budget_mb);
}

void add_time_limit_option(CLI::App* sub, double& seconds) {
  sub->add_option(
         "--time-limit-s", seconds,
         "stop after this many seconds with exit code 4 (no certificate either way), saying how far the "
         "work got; 0: no limit")
      ->capture_default_str();
}

void start_time_limit(double seconds) {
  if (!(seconds >= 0 && std::isfinite(seconds)))
    throw Error("--time-limit-s: must be a finite number of seconds >= 0 (got " + shortest(seconds) +
                "); give 0 for no limit");
  // For the rest of the command, on its main thread (the workers it starts inherit it).
  static std::optional<StopScope> command;
  command.reset();
  command.emplace(StopCondition::after(seconds));
}

std::vector<Vec2> interior_points(const PolygonSet& set, int n) {
  std::vector<Vec2> points;
  const auto box = geometry::bounding_box(set);
  if (!box) return points;
  // A coarse grid, visited in a fixed scattered order, keeps the points apart.
  constexpr int kGrid = 23;
  for (int k = 0; k < kGrid * kGrid && static_cast<int>(points.size()) < n; ++k) {
    const int cell = (k * 97) % (kGrid * kGrid);
    const double x = (*box).xmin + ((*box).xmax - (*box).xmin) * (cell % kGrid + 0.5) / kGrid;
    const double y = (*box).ymin + ((*box).ymax - (*box).ymin) * (cell / kGrid + 0.5) / kGrid;
    if (geometry::locate(set, geometry::exact_point({x, y})) == Certainty::Inside) points.push_back({x, y});
  }
  return points;
}

PlainPolygonSet sector_at(const Sensor& s, const Vec2& pose, const mpq_class& heading_deg) {
  return geometry::to_plain(sensor::visibility_area(s, geometry::exact_point(pose), heading_deg, 0.05).outer);
}

double ray_hit(const PlainPolygonSet& set, const Vec2& p, double phi) {
  for (const PlainPolygon& poly : set)
    if (in_polygon(poly, p)) return 0;
  const double ux = std::cos(phi), uy = std::sin(phi);
  double best = std::numeric_limits<double>::infinity();
  auto scan = [&](const std::vector<Vec2>& ring) {
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const Vec2 a = ring[i], b = ring[(i + 1) % ring.size()];
      const double ex = b.x - a.x, ey = b.y - a.y, den = ux * ey - uy * ex;
      if (den == 0) continue;
      const double wx = a.x - p.x, wy = a.y - p.y;
      const double t = (wx * ey - wy * ex) / den, s = (wx * uy - wy * ux) / den;
      if (t >= 0 && s >= 0 && s <= 1) best = std::min(best, t);
    }
  };
  for (const PlainPolygon& poly : set) {
    scan(poly.outer);
    for (const auto& h : poly.holes) scan(h);
  }
  return std::isfinite(best) ? best : -1;
}

Progress::Progress(bool quiet) : quiet_(quiet), terminal_(isatty(STDERR_FILENO) == 1) {}

void Progress::show(const char* format, ...) {
  if (quiet_) return;
  // A log gets a line every few seconds: enough to see that the work moves.
  constexpr double kLogEvery_s = 5;
  const double now = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  if (!terminal_ && now - last_s_ < kLogEvery_s) return;
  last_s_ = now;
  char line[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(line, sizeof line, format, args);
  va_end(args);
  if (terminal_) {
    std::fprintf(stderr, "\r%s\033[K", line);  // erase what a longer line left
    live_ = true;
  } else {
    std::fprintf(stderr, "%s\n", line);
  }
}

void Progress::finish() {
  if (live_) std::fputc('\n', stderr);
  live_ = false;
}

void add_quiet_option(CLI::App* sub, bool& quiet) {
  sub->add_flag("--quiet", quiet, "print no progress lines on stderr (a log gets one every 5 s at most)");
}

}  // namespace revisit::cli
