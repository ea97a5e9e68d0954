// revisit — the library's front door: load a map, plan a certified revisit (or get a
// certified no-plan), compute the launch region, the certified sets of one landmark or one
// leg, simulate a plan, export it as a mission. The command line is written on top of these
// calls, and so is the Python module.
//
// Everything here is plain values: maps, plans and sets in doubles (local metres, the written
// copies of the exact sets: an inner set's points all lie inside it, an outer set's polygons
// hold it), strings of the files the command line writes. No CGAL type crosses this header.
//
// Errors: revisit::Error is bad input (its message names the file, the feature and the fix);
// revisit::Stopped is a call stopped by its time limit or its stop flag (no certificate
// either way); revisit::InternalError is a bug of revisit, to be reported.
//
// Threads: each call is independent (its own sets, its own time limit and stop flag); calls
// may run on several threads at once. A call uses `threads` workers of its own.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "revisit/core/certainty.h"
#include "revisit/core/error.h"
#include "revisit/core/map.h"
#include "revisit/core/plain_polygon.h"
#include "revisit/core/time_limit.h"
#include "revisit/core/version.h"
#include "revisit/io/plan/plan_file.h"

namespace revisit {

using io::plan::PlanFile;
using io::plan::PlanLeg;

/// The library's version ("0.1.0"), from the project's.
std::string version();

// ---- maps --------------------------------------------------------------------------------

/// Reads and checks the map file at `path` (JSON, DESIGN.md §6). Throws Error listing every
/// problem, one per line.
Map load_map(const std::string& path);

/// The same from JSON text; `source` names it in messages and in plan.json's "map".
Map load_map_json(const std::string& json_text, const std::string& source = "<json>");

// ---- charts ------------------------------------------------------------------------------

/// What a map made from charted features says besides them (the flags of `revisit
/// import-csv` and `import-chart`, same names and defaults).
struct MapSettings {
  std::string target;                ///< the target's id (import_chart: empty gives the first point by id)
  std::vector<double> start_lonlat;  ///< the start: LON LAT (degrees, WGS-84) …
  std::vector<double> start_m;       ///< … or X Y (local metres): exactly one of the two
  double start_radius_m = 0;
  std::string name;  ///< the map's name (empty: the input's file name)
  double range_min_m = 2, range_max_m = 15, half_aperture_deg = 20;
  double heading_error_deg = 5, speed_mps = 1, speed_error = 0.1;
  std::optional<double> max_leg_length_m;
  double current_mps = 0;
  std::string areas_as = "obstacles";  ///< what the areas become: obstacles or landmarks
};

/// The options of `revisit import-chart`.
struct ChartRequest {
  std::string cell;                        ///< an S-57 ENC cell (.000), read by GDAL
  std::vector<double> window;              ///< LON0 LAT0 LON1 LAT1 (degrees), empty: the whole cell
  std::optional<double> position_error_m;  ///< every point's (nothing: from the zones of confidence)
  MapSettings map;
  std::string map_file = "<chart>";  ///< names the map in the map reader's messages
  /// Called with each line of the report (counts per class, errors used), also when the import
  /// then fails on the features it read.
  std::function<void(const std::string&)> report;
};

struct ChartResult {
  std::string json;  ///< the map file's text (judged valid by the map reader)
  Map map;           ///< the map, as read back
  GeoOrigin origin;  ///< the local frame's origin, as computed (the window's south-west corner)
  std::vector<std::string> points;  ///< the ids of every point kept (the target among them), by id
  std::vector<std::string> report;  ///< the report's lines
};

/// Throws Error for bad options of `request` (window, position error, start, areas_as), before
/// anything is read.
void check_chart_request(const ChartRequest& request);

/// The map of an S-57 cell (`revisit import-chart`): its WRECKS, OBSTRN and UWTROC points in
/// the window as landmarks, OBSTRN areas as obstacles (or landmarks), each point's position
/// error from its zone of confidence (CATZOC A1 5 m, A2 20 m, B 50 m, C 500 m). Throws Error
/// naming the cell, the feature and the fix.
ChartResult import_chart(const ChartRequest& request);

/// WGS-84 positions [lon, lat] (degrees) of local points (metres) of a map with an origin.
/// Throws Error if the map has none.
std::vector<std::pair<double, double>> to_wgs84(const Map& map, const std::vector<Vec2>& local);

// ---- the browser viewer ------------------------------------------------------------------

/// Whether this build holds the browser viewer (viz/).
bool viewer_available();

/// One self-contained HTML page of the viewer showing `layers` ((file name, text) of layer
/// files in local metres, "revisit:frame": "local-enu-metres"), titled `title`. Throws Error
/// saying what to install when the viewer is not available.
std::string html_page(const std::string& title,
                      const std::vector<std::pair<std::string, std::string>>& layers);

// ---- what every long call takes ----------------------------------------------------------

/// How far a long call has got: `done` of at most `total` units of `stage` ("edges": the
/// search's candidate edges; "first legs": the launch region's), `found` of them successful,
/// `seconds` since the call started.
struct Progress {
  std::string stage;
  int done = 0;
  int found = 0;
  int total = 0;
  double seconds = 0;
};

/// A call's time limit, stop flag and progress callback.
struct Control {
  double time_limit_s = 0;                  ///< stop with Stopped after this long (0: no limit)
  const std::atomic<bool>* stop = nullptr;  ///< set it to true (any thread) to stop the call
  /// Called now and then from the calling thread's search (not concurrently with itself).
  std::function<void(const Progress&)> progress;
};

// ---- plan and launch ---------------------------------------------------------------------

/// Most worker threads of a call: this many per core. More only add memory and switching
/// (100000 threads aborted the process).
inline constexpr int kMaxThreadsPerCore = 4;

/// The options of a plan (the `revisit plan` flags, same names and defaults).
struct PlanRequest {
  int method = 1;                      ///< departure method: 1 leave while seeing, 2 turn on the spot
  double heading_cell_deg = 2.5;       ///< heading cell width, degrees (divides 360)
  int k = 8;                           ///< candidate edges per landmark: the K nearest, plus the target
  std::optional<double> tol_m;         ///< arc tolerance, metres (nothing: the sonar's default)
  double margin_m = kDefaultMargin_m;  ///< how far inside its exact set a guarantee is read, metres
  int threads = 0;                     ///< worker threads (0: all cores; at most kMaxThreadsPerCore per core)
  double memory_mb = 2048;             ///< the caches' memory budget, MiB (a whole number)
  bool full_graph = false;             ///< evaluate every candidate edge (the graph of Fig. 8)
  bool in_order = false;               ///< a tour visits its targets in the map's order
  double relocation_error_m = 0;       ///< the relocation error radius, metres
  std::optional<double> current_mps;   ///< the current the plan must hold in (nothing: the map's)
  bool miss_robust = false;            ///< only miss-robust legs
  bool recovery = false;               ///< also a certified recovery from every leg's timeout region
  double recovery_turn_m = 0;          ///< with `recovery`: how far the turn onto a recovery may go, metres
  bool launch_parts = false;           ///< launch: also every (landmark, heading) part (--parts)
  /// plan.json's "map" (nothing: the map's source, as load_map was given it).
  std::optional<std::string> map_file;
  Control control;
};

/// A plan, or a certified no-plan, with the files `revisit plan` writes.
struct PlanResult {
  PlanFile file;  ///< the plan as plan.json holds it (legs, tour, cost, parameters)
  bool found() const { return file.found; }
  /// Why there is no plan at this resolution (empty when found).
  const std::string& no_plan_reason() const { return file.reason; }
  std::string json;                         ///< plan.json
  std::string layers;                       ///< layers.local.geojson (local metres)
  std::optional<std::string> layers_wgs84;  ///< layers.geojson (RFC 7946), maps with an origin
  std::string svg;                          ///< plan.svg
  double seconds = 0;                       ///< the call's wall time
  /// What a user must know that is not an error: legs whose relocation is not certified at
  /// the request's relocation error, a WGS-84 layer that cannot be drawn.
  std::vector<std::string> warnings;
};

/// Plans on `map`. Throws Error for bad options, Stopped at the time limit or stop flag.
PlanResult plan(const Map& map, const PlanRequest& request);

/// One part of the launch region: from every point of `region` a first leg at `heading_deg`
/// certainly detects `landmark_id` first, and a certified chain of cost `cost_m` goes on
/// from there to the target (PlanRequest::launch_parts only).
struct LaunchPart {
  std::string landmark_id;
  double heading_deg = 0;
  double cost_m = 0;
  PlainPolygonSet region;  ///< written inside the exact part
};

/// The launch region's points whose first leg goes to one landmark: the union of its parts.
struct LaunchLandmark {
  std::string id;
  int headings = 0;                  ///< its non-empty parts, one per commanded heading
  std::vector<double> headings_deg;  ///< those headings, degrees clockwise from North
  double cost_m = 0;                 ///< its certified chain's cost to the target
  double area_m2 = 0;                ///< the area of the union of its parts
  PlainPolygonSet region;            ///< that union, written inside it
};

/// The certified launch region: every point from which a certified plan exists.
struct LaunchResult {
  PlainPolygonSet region;                 ///< the union of every part, written inside it
  std::vector<LaunchLandmark> landmarks;  ///< the first landmarks, by the map's order
  std::vector<LaunchPart> parts;          ///< PlanRequest::launch_parts: every part, by landmark then heading
  double area_m2 = 0;                     ///< the union's area
  int part_count = 0;                     ///< non-empty (landmark, heading) parts
  int reachable_landmarks = 0;            ///< landmarks with a certified chain to the target
  int evaluated_edges = 0;
  std::string layers;                       ///< launch.local.geojson
  std::optional<std::string> layers_wgs84;  ///< launch.geojson, maps with an origin
  std::string svg;                          ///< launch.svg
  double seconds = 0;
  std::vector<std::string> warnings;  ///< a WGS-84 layer that cannot be drawn
};

/// The launch region of `map` (the request's plan-only fields are ignored: full_graph,
/// in_order, recovery, map_file).
LaunchResult launch(const Map& map, const PlanRequest& request);

/// Where one point leads (`revisit launch --at`): the plan from that point as the start,
/// which needs only that point's first legs and the chain search from them, not the region.
struct LaunchAt {
  Vec2 point;               ///< local metres
  bool found = false;       ///< a certified plan from `point`
  std::string landmark_id;  ///< its first landmark
  double heading_deg = 0;   ///< its first leg's commanded heading, clockwise from North
  double chain_cost_m = 0;  ///< the chain's cost from the first landmark on (the region's cost_m)
  double cost_m = 0;        ///< the whole plan's cost, the first leg included
  int legs = 0;
  std::string reason;  ///< no plan: why (PlanResult::no_plan_reason)
  double seconds = 0;
};
/// Throws Error for a point outside the map's domain or a tour.
LaunchAt launch_at(const Map& map, const Vec2& point, const PlanRequest& request);
/// The local metres of a WGS-84 position (longitude, latitude) on a map with an origin; throws
/// Error without one.
Vec2 to_local(const Map& map, double longitude, double latitude);

/// The files of a result, (name, text), as write_plan and write_launch write them.
std::vector<std::pair<std::string, std::string>> plan_files(const PlanResult& result);
std::vector<std::pair<std::string, std::string>> launch_files(const LaunchResult& result);

/// Every file name `revisit plan` (launch) may write into its folder: a run removes those of an
/// earlier run that it does not write, so that a folder never mixes two runs.
const std::vector<std::string>& plan_outputs();
const std::vector<std::string>& launch_outputs();

/// Writes a result's files into the folder `out` atomically (all of them or none; files of an
/// earlier run that this one does not write are removed): plan.json, plan.svg, the layers.
/// `extra` files (name, text) are written with them. Returns the paths written, plan.json
/// first.
std::vector<std::string> write_plan(const PlanResult& result, const std::string& out,
                                    const std::vector<std::pair<std::string, std::string>>& extra = {});
/// launch.svg and the layers.
std::vector<std::string> write_launch(const LaunchResult& result, const std::string& out);

/// Reads plan.json text and checks it against `map` (Error naming the file and the fix).
PlanFile read_plan_json(const std::string& json_text, const Map& map, const std::string& source = "<json>");

// ---- the certified sets of one landmark and of one leg -----------------------------------

/// A certified pair: the inner set (every point has the property) and the outer set (no point
/// outside it has it), written the safe way, with their exact areas (approximately).
struct InnerOuter {
  PlainPolygonSet inner, outer;
  double inner_area_m2 = 0, outer_area_m2 = 0;
};

struct RegmapRequest {
  std::string landmark;  ///< the landmark's id
  double heading_deg = 0;
  double cell_deg = 2.5;
  std::optional<double> tol_m;
  double margin_m = kDefaultMargin_m;
};

/// The registration map of a landmark over a heading cell (paper eq. 6-7), and its 2-d
/// projection A2D (any heading).
struct RegmapResult {
  InnerOuter slice, a2d;
};
RegmapResult regmap(const Map& map, const RegmapRequest& request);

struct BackprojectRequest {
  std::string to;                   ///< the goal landmark's id
  std::optional<std::string> from;  ///< the departure landmark's id (nothing: the start)
  double heading_deg = 0;           ///< the commanded heading (the nearest on the grid is used)
  int method = 1;
  double cell_deg = 2.5;
  std::optional<double> tol_m;
  double margin_m = kDefaultMargin_m;
  double relocation_error_m = 0;
};

/// The sets of one leg (DESIGN.md §2.5): BACK, WBACK, BACKF and the departure set.
struct BackprojectResult {
  double heading_deg = 0;     ///< the commanded heading used
  PlainPolygonSet back;       ///< inner: every course reaches the goal
  PlainPolygonSet wback;      ///< outer: what the forbidden areas remove
  PlainPolygonSet backf;      ///< inner: every course detects the goal first
  PlainPolygonSet departure;  ///< inner: the link set (from a landmark)
  double backf_area_m2 = 0, departure_area_m2 = 0;
  bool start_inside = false;                     ///< from the start: it lies in BACKF
  std::vector<std::string> forbidden_landmarks;  ///< the ids a leg must not detect first
};
BackprojectResult backproject(const Map& map, const BackprojectRequest& request);

// ---- simulate and export -----------------------------------------------------------------

struct SimulateRequest {
  int samples = 2000;  ///< trajectories per leg
  std::uint64_t seed = 1;
  std::optional<double> current_mps;  ///< the water's (nothing: the plan's)
};

/// Per leg: the trajectories flown and how many did not certainly detect the goal first.
struct SimulatedLeg {
  std::string from, to;  ///< ids ("start" for the start)
  double heading_deg = 0;
  long trajectories = 0, failures = 0;
  double min_detection_m = 0, max_detection_m = 0;
};
struct SimulateResult {
  std::vector<SimulatedLeg> legs;
  long failures = 0;
};

/// Random trajectories of every leg of a found plan, each with its own heading error, speed
/// and (in a current) water (sim::simulate).
SimulateResult simulate(const Map& map, const PlanFile& plan, const SimulateRequest& request);

struct DiveRequest {
  long dives = 1000;
  std::uint64_t seed = 1;
  std::optional<double> current_mps;  ///< the water's (nothing: the plan's)
  double miss_rate = 0;               ///< the chance that a detection of the goal is missed
};
struct DiveResult {
  long dives = 0, failed = 0, misses = 0;
};

/// Whole dives: every leg after the first starts with a relocation on the sonar fix to its
/// departure point (sim::simulate_dives).
DiveResult simulate_dives(const Map& map, const PlanFile& plan, const DiveRequest& request);

/// The `revisit export` flags (io::mission::MissionOptions).
struct ExportRequest {
  std::optional<double> speed_mps;  ///< commanded speed (nothing: the map's)
  double depth_m = 0;
  double turn_s = 0;
  double lead_in_m = 15;
  double dive_timeout_s = 0;
  std::string plan_source = "plan.json";  ///< how the mission names its plan
};

/// The MOOS-IvP mission of a found plan: file name → contents (revisit.bhv, mission.md).
std::vector<std::pair<std::string, std::string>> export_mission(const Map& map, const PlanFile& plan,
                                                                const ExportRequest& request);
/// The files export_mission writes for `map`, (the .bhv named after the map, mission.md): the
/// names `revisit export` clears of an earlier run when it fails (as plan_outputs).
std::vector<std::string> export_outputs(const Map& map);

}  // namespace revisit
