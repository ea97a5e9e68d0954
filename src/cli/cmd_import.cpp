// revisit import-csv: turns a chart export (a CSV of charted point features, optionally a
// GeoJSON of areas) into a map file, so that a user can plan on their own chart.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>

#include "commands.h"
#include "import_map.h"
#include "revisit/core/error.h"
#include "revisit/io/files/user_file.h"
#include "revisit/io/geodesy/geo.h"
#include "revisit/io/import/import.h"

namespace revisit::cli {
namespace {

namespace fs = std::filesystem;

struct ImportOptions {
  std::string csv;
  std::optional<double> origin_lat, origin_lon;
  std::string areas;
  double position_error_m = 0;
  MapOptions map;
};

int run_import(const ImportOptions& o) {
  check_map_options(o.map);
  refuse_overwriting_input(o.map.out, o.csv, "csv");
  if (!o.areas.empty()) refuse_overwriting_input(o.map.out, o.areas, "--areas");
  const std::unique_ptr<io::files::OutputDir> out = open_map_output(o.map);
  std::vector<io::import::Charted> points = io::import::parse_csv_points(
      io::files::read_user_file(o.csv, "CSV file", io::files::kMaxMapBytes), o.csv);
  const std::vector<io::import::Charted> areas =
      o.areas.empty() ? std::vector<io::import::Charted>{} : io::import::read_geojson_areas(o.areas);
  for (io::import::Charted& c : points) c.position_error_m = o.position_error_m;

  // Default origin: the south-west corner of the charted points, so local metres are positive.
  GeoOrigin origin;
  origin.lat_deg = o.origin_lat.value_or(HUGE_VAL);
  origin.lon_deg = o.origin_lon.value_or(HUGE_VAL);
  for (const io::import::Charted& c : points) {
    if (!o.origin_lat) origin.lat_deg = std::min(origin.lat_deg, c.shape[0].lat_deg);
    if (!o.origin_lon) origin.lon_deg = std::min(origin.lon_deg, c.shape[0].lon_deg);
  }
  const io::geodesy::LocalFrame frame(origin);  // throws for a bad --origin-lat/--origin-lon
  write_imported_map(o.map, *out, origin, std::move(points), areas, o.csv, "row",
                     fs::path(o.csv).stem().string());
  return 0;
}

}  // namespace

void add_import(CLI::App& app, Runner& run) {
  auto o = std::make_shared<ImportOptions>();
  CLI::App* sub = app.add_subcommand(
      "import-csv",
      "Make a map file from a chart export: a CSV of points (lon,lat,id|name), optional GeoJSON areas");
  sub->add_option("csv", o->csv, "CSV of charted points: header row with lon, lat and id or name columns")
      ->required();
  sub->add_option("--target", o->map.target, "id (or name) of the CSV row that is the target")->required();
  sub->add_option("--origin-lat", o->origin_lat, "origin latitude, degrees (default: southernmost point)");
  sub->add_option("--origin-lon", o->origin_lon, "origin longitude, degrees (default: westernmost point)");
  sub->add_option("--areas", o->areas, "GeoJSON FeatureCollection of Polygon areas (WGS-84)");
  sub->add_option("--name", o->map.name, "map name (default: the CSV file name)");
  sub->add_option("--position-error-m", o->position_error_m,
                  "charted position error radius of every landmark, metres")
      ->capture_default_str();
  add_map_options(*sub, o->map);
  sub->callback([&run, o] { run = [o] { return run_import(*o); }; });
}

}  // namespace revisit::cli
