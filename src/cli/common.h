// Helpers shared by the subcommands: option parsing, layers and figures.
#pragma once

#include <CLI/CLI.hpp>

#include <array>
#include <chrono>
#include <string>
#include <utility>
#include <vector>

#include "revisit/core/box.h"
#include "revisit/core/certainty.h"
#include "revisit/core/error.h"
#include "revisit/core/kernel.h"
#include "revisit/core/map.h"
#include "revisit/io/layers/figures.h"
#include "revisit/io/layers/geojson.h"
#include "revisit/io/layers/svg.h"
#include "revisit/motion/problem.h"
#include "revisit/revisit.h"

namespace revisit::cli {

// The pieces of figures and layers every command draws with (revisit/io/layers/figures.h).
using io::layers::add_landmark_feature;
using io::layers::draw_landmark;
using io::layers::figure_box;
using io::layers::fixed;
using io::layers::paint;
using io::layers::shortest;

/// The help of every command's --tol-m (motion::default_tol_m).
inline constexpr const char* kTolHelp =
    "arc tolerance, metres (default: 0.01, or the sonar's range_max_m / 1500 when larger, at most 0.5)";

/// The flag of a library parameter (revisit::Parameter, e.g. "tol_m" → "--tol-m"), from the
/// one table of them; a parameter missing from it is printed as the library names it.
std::string flag_of(const std::string& parameter);

/// The message of `e` as the command line prints it: a parameter named by its flag, e.g.
/// "--tol-m: must be a positive number of metres".
std::string user_message(const Error& e);

/// The exact rational of a user value in degrees (a double is a rational).
mpq_class exact_deg(double deg);

/// This command's flag for each library parameter it sets: ("tol_m", "--tol-m"), …
using FlagNames = std::vector<std::pair<std::string, std::string>>;

/// The library's error about one of `flags`' parameters worded with this command's flag for
/// it (for the few parameters whose flag is not the same in every command, see flag_of; e.g.
/// the heading cell width is --heading-cell-deg in plan, --cell-deg elsewhere); any other
/// error as it is.
Error flagged(const Error& e, const FlagNames& flags);

/// Calls f (a library check or construction); an error about one of `flags`' parameters is
/// rethrown naming the flag.
template <class F>
decltype(auto) naming_flags(const FlagNames& flags, F&& f) {
  try {
    return f();
  } catch (const Error& e) {
    throw flagged(e, flags);
  }
}

/// A heading cell width flag: in [0.1, 45] degrees, dividing 360 (motion::exact_cell_width;
/// throws Error naming the flag).
mpq_class cell_width(double cell_deg, const std::string& flag);

/// The problem a command solves: checked once (motion::Problem), an error about the heading
/// cell width naming `cell_flag`.
motion::Problem problem_of(const Map& map, const motion::Resolution& resolution,
                           const std::string& cell_flag);

/// The doubles written for a certified set: an inner set is rounded so that every written
/// point lies in it, an outer set so that the written polygons hold it (checked exactly).
PlainPolygonSet written(const InnerSet& set);
PlainPolygonSet written(const OuterSet& set);

/// Progress of long work on stderr: on a terminal one live line, rewritten in place; to a file
/// or a pipe one full line every 5 s at most (a log, not thousands of carriage returns);
/// nothing at all when quiet (--quiet).
class Progress {
 public:
  explicit Progress(bool quiet);
  /// Shows the line (printf-style), or skips it when the last one written is too recent.
  void show(const char* format, ...) __attribute__((format(printf, 2, 3)));
  /// Ends a live line (the next output starts on a line of its own).
  void finish();

 private:
  bool quiet_;
  bool terminal_;
  bool live_ = false;  ///< a live line is open
  double last_s_ = -1e300;
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
};

/// Registers `--quiet` (plan, launch, pave): no progress lines.
void add_quiet_option(CLI::App* sub, bool& quiet);

/// Throws Error naming the flag when a numeric flag of the chosen subcommand of `app` was
/// given a value that is not a finite number (nan, inf, 1e999): every flag, in one place,
/// before any work (a NaN reached the map an import writes, and was reported as its key).
void refuse_non_finite_flags(const CLI::App& app);

/// The worker threads to use for `--threads requested` (0: all cores): at most
/// kMaxThreadsPerCore per core, with a warning on stderr when capped.
int capped_threads(int requested);

/// After a run with `--memory-mb budget_mb`: a warning on stderr when the process's peak
/// resident memory `peak_mib` went above the budget (the budget bounds the caches of exact
/// sets; the libraries, the map and each thread's exact work come on top of it).
void warn_memory_budget(double peak_mib, double budget_mb);

/// Registers `--time-limit-s` (plan, launch, pave): seconds, 0 for none.
void add_time_limit_option(CLI::App* sub, double& seconds);

/// Checks --time-limit-s (≥ 0, finite) and starts its clock (revisit/core/time_limit.h).
void start_time_limit(double seconds);

/// Registers `--margin-m` (how far inside its exact set a guarantee is read).
void add_margin_option(CLI::App* sub, double& margin_m);

/// --current-mps: the largest current the plan must hold under, overriding the map's
/// motion.current_mps (m/s, any direction, constant during a leg).
void add_current_option(CLI::App* sub, std::optional<double>& current_mps);
/// `map` with its current set to `current_mps` when given (checked: Error about --current-mps).
Map with_current(Map map, const std::optional<double>& current_mps);

/// Up to n points of the set's interior (deterministic: a grid scan from the box centre).
std::vector<Vec2> interior_points(const PolygonSet& set, int n);

/// The FLS sector at a pose for drawing (outer polygon, doubles).
PlainPolygonSet sector_at(const Sensor& s, const Vec2& pose, const mpq_class& heading_deg);

/// Distance along the ray from p at internal angle phi (radians) to the set's first point
/// (0 inside), or a negative number when it misses: display only, in doubles.
double ray_hit(const PlainPolygonSet& set, const Vec2& p, double phi);

}  // namespace revisit::cli
