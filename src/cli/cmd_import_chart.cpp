// revisit import-chart: turns an S-57 ENC cell (read by GDAL, io/import/chart.h) into a map file:
// the charted wrecks, obstructions and underwater rocks of a window as point landmarks, the
// obstruction areas as obstacles (or landmarks), each point's position error from the zone of
// confidence it lies in. The work is the front door's revisit::import_chart (src/api/chart.cpp,
// also Python's revisit.import_chart); this file reads the flags and writes the map atomically.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

#include "commands.h"
#include "import_map.h"
#include "revisit/core/error.h"
#include "revisit/revisit.h"

namespace revisit::cli {
namespace {

namespace fs = std::filesystem;

struct ChartOptions {
  std::string cell;
  std::vector<double> window;  ///< LON0 LAT0 LON1 LAT1 (degrees), empty: the whole cell
  std::optional<double> position_error_m;
  MapOptions map;
};

std::string decimals(double v, int n) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", n, v);
  return buf;
}

int run_import_chart(const ChartOptions& o) {
  ChartRequest request;
  request.cell = o.cell;
  request.window = o.window;
  request.position_error_m = o.position_error_m;
  request.map = o.map;
  request.map_file = o.map.out;
  request.report = [](const std::string& line) { std::cerr << line << "\n"; };
  check_chart_request(request);
  refuse_overwriting_input(o.map.out, o.cell, "the chart cell");
  const std::unique_ptr<io::files::OutputDir> out = open_map_output(o.map);
  const ChartResult made = import_chart(request);
  out->write(fs::path(o.map.out).filename().string(), made.json);
  out->commit();
  const Map& map = made.map;
  std::cout << "wrote " << o.map.out << ": " << map.landmarks.size() << " landmarks, target "
            << map.target().id << ", " << map.obstacles.size() << " obstacles; origin lat "
            << decimals(made.origin.lat_deg, 7) << ", lon " << decimals(made.origin.lon_deg, 7)
            << "; start at [" << decimals(map.start.shape[0].x, 1) << ", "
            << decimals(map.start.shape[0].y, 1) << "] m\n";
  return 0;
}

}  // namespace

void add_import_chart(CLI::App& app, Runner& run) {
  auto o = std::make_shared<ChartOptions>();
  CLI::App* sub = app.add_subcommand(
      "import-chart",
      "Make a map file from an S-57 ENC cell (GDAL): wrecks, obstructions and rocks as landmarks");
  sub->add_option("cell", o->cell, "S-57 ENC cell (.000 file, e.g. a NOAA ENC US5FL4DR.000)")->required();
  sub->add_option(
         "--window", o->window,
         "LON0 LAT0 LON1 LAT1: keep the features in this box (degrees, WGS-84); its south-west corner "
         "is the map's origin (default: the whole cell, origin at the south-west corner of its features)")
      ->expected(4);
  sub->add_option("--target", o->map.target,
                  "id (CLASS_LNAM, e.g. WRECKS_02261104C63D1CCC) of the point that is the target")
      ->required();
  sub->add_option("--name", o->map.name, "map name (default: the cell's file name)");
  sub->add_option("--position-error-m", o->position_error_m,
                  "position error radius of every landmark, metres (default: from the zones of confidence, "
                  "CATZOC A1 5, A2 20, B 50, C 500; D, U or no zone refused)");
  add_map_options(*sub, o->map);
  sub->callback([&run, o] { run = [o] { return run_import_chart(*o); }; });
}

}  // namespace revisit::cli
