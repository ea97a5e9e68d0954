#include "import_map.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "revisit/api/import.h"
#include "revisit/core/error.h"
#include "revisit/io/files/output.h"
#include "revisit/io/map/map_reader.h"

namespace revisit::cli {
namespace {

namespace fs = std::filesystem;

std::string decimals(double v, int n) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", n, v);
  return buf;
}

}  // namespace

void add_map_options(CLI::App& sub, MapOptions& o) {
  sub.add_option("--out", o.out, "map file to write (JSON)")->required();
  sub.add_option("--start-lonlat", o.start_lonlat, "start position: LON LAT (degrees, WGS-84)")->expected(2);
  sub.add_option("--start-m", o.start_m, "start position: X Y (local metres, East and North of the origin)")
      ->expected(2);
  sub.add_option("--start-radius-m", o.start_radius_m, "start uncertainty radius, metres")
      ->capture_default_str();
  sub.add_option("--areas-as", o.areas_as, "what the areas become: obstacles or landmarks")
      ->capture_default_str();
  sub.add_option("--range-min-m", o.range_min_m, "sonar blind range, metres")->capture_default_str();
  sub.add_option("--range-max-m", o.range_max_m, "sonar maximum range, metres")->capture_default_str();
  sub.add_option("--half-aperture-deg", o.half_aperture_deg, "HALF the sonar beam width, degrees")
      ->capture_default_str();
  sub.add_option("--heading-error-deg", o.heading_error_deg, "compass error half width, degrees")
      ->capture_default_str();
  sub.add_option("--speed-mps", o.speed_mps, "commanded speed, m/s")->capture_default_str();
  sub.add_option("--speed-error", o.speed_error, "relative speed error (0.1 = +/-10 %)")
      ->capture_default_str();
  sub.add_option("--max-leg-length-m", o.max_leg_length_m, "longest leg, metres (default: unbounded)");
  sub.add_option("--current-mps", o.current_mps,
                 "largest current, m/s, any direction, constant during a leg (0: still water)")
      ->capture_default_str();
}

void check_map_options(const MapOptions& o) { api::check_map_settings(o); }

void refuse_overwriting_input(const std::string& out, const std::string& input, const std::string& flag) {
  std::error_code ec, ec_out, ec_in;
  const fs::path a = fs::weakly_canonical(out, ec_out), b = fs::weakly_canonical(input, ec_in);
  const bool same = fs::equivalent(out, input, ec) || (!ec_out && !ec_in && !a.empty() && a == b);
  if (same)
    throw Error("--out " + out + ": is the input file " + input + " (" + flag +
                "); writing the map there would overwrite it; give another --out, e.g. maps/mine.json");
}

std::unique_ptr<io::files::OutputDir> open_map_output(const MapOptions& o) {
  const fs::path out_path(o.out);
  const std::string file = out_path.filename().string();
  if (!out_path.has_filename() || file == "." || file == "..")
    throw Error("--out: " + o.out + " is a folder; give the map file name, e.g. maps/mine.json");
  return std::make_unique<io::files::OutputDir>(
      out_path.has_parent_path() ? out_path.parent_path().string() : std::string("."),
      std::vector<std::string>{file});
}

Map write_imported_map(const MapOptions& o, io::files::OutputDir& out, const GeoOrigin& origin,
                       std::vector<io::import::Charted> points, const std::vector<io::import::Charted>& areas,
                       const std::string& source, const std::string& what, const std::string& default_name) {
  ChartResult made =
      api::imported_map(o, origin, std::move(points), areas, source, what, default_name, o.out);
  out.write(fs::path(o.out).filename().string(), made.json);
  out.commit();
  const Map& map = made.map;
  std::cout << "wrote " << o.out << ": " << map.landmarks.size() << " landmarks, target " << map.target().id
            << ", " << map.obstacles.size() << " obstacles; origin lat " << decimals(origin.lat_deg, 7)
            << ", lon " << decimals(origin.lon_deg, 7) << "; start at [" << decimals(map.start.shape[0].x, 1)
            << ", " << decimals(map.start.shape[0].y, 1) << "] m\n";
  return std::move(made.map);
}

}  // namespace revisit::cli
