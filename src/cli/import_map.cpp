#include "import_map.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "revisit/core/error.h"
#include "revisit/io/map_reader.h"
#include "revisit/io/output.h"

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

void check_map_options(const MapOptions& o) {
  if (o.areas_as != "obstacles" && o.areas_as != "landmarks")
    throw Error("--areas-as: must be obstacles or landmarks (got " + o.areas_as + ")");
  if (o.start_lonlat.empty() == o.start_m.empty())
    throw Error(
        "--start-lonlat / --start-m: give exactly one: the start as LON LAT (degrees) or X Y (local metres)");
}

void refuse_overwriting_input(const std::string& out, const std::string& input, const std::string& flag) {
  std::error_code ec, ec_out, ec_in;
  const fs::path a = fs::weakly_canonical(out, ec_out), b = fs::weakly_canonical(input, ec_in);
  const bool same = fs::equivalent(out, input, ec) || (!ec_out && !ec_in && !a.empty() && a == b);
  if (same)
    throw Error("--out " + out + ": is the input file " + input + " (" + flag +
                "); writing the map there would overwrite it; give another --out, e.g. maps/mine.json");
}

std::unique_ptr<io::OutputDir> open_map_output(const MapOptions& o) {
  const fs::path out_path(o.out);
  const std::string file = out_path.filename().string();
  if (!out_path.has_filename() || file == "." || file == "..")
    throw Error("--out: " + o.out + " is a folder; give the map file name, e.g. maps/mine.json");
  return std::make_unique<io::OutputDir>(
      out_path.has_parent_path() ? out_path.parent_path().string() : std::string("."),
      std::vector<std::string>{file});
}

Map write_imported_map(const MapOptions& o, io::OutputDir& out, const GeoOrigin& origin,
                       std::vector<io::Charted> points, const std::vector<io::Charted>& areas,
                       const std::string& source, const std::string& what, const std::string& default_name) {
  const auto target_it =
      std::find_if(points.begin(), points.end(), [&](const io::Charted& c) { return c.id == o.target; });
  if (target_it == points.end())
    throw Error(source + ": --target " + o.target + ": no " + what +
                " has this id; give the id (or name) of a charted feature, e.g. " +
                (points.empty() ? std::string("WRECKS_02261104C63D1CCC") : points.front().id));
  const io::Charted target = *target_it;
  points.erase(target_it);

  io::ImportedMap m;
  m.name = o.name.empty() ? default_name : o.name;
  m.origin = origin;
  if (!o.start_lonlat.empty())
    m.start_lonlat = io::LonLat{o.start_lonlat[0], o.start_lonlat[1]};
  else
    m.start_m = Vec2{o.start_m[0], o.start_m[1]};
  m.start_radius_m = o.start_radius_m;
  m.sensor = {o.range_min_m, o.range_max_m, o.half_aperture_deg};
  m.motion = {o.heading_error_deg, o.speed_mps, o.speed_error, o.max_leg_length_m, o.current_mps};
  m.areas_as_landmarks = o.areas_as == "landmarks";
  const std::string text = io::imported_map_text(m, target, points, areas);
  // The map reader is the judge: what it refuses is not written (every problem is listed,
  // named by the output file and the feature).
  io::MapDiagnosis diagnosis = io::diagnose_map_text(text, o.out);
  if (!diagnosis.map) {
    std::string message = "the imported map would not be valid:";
    for (const std::string& p : diagnosis.problems) message += "\n" + p;
    throw Error(message);
  }
  out.write(fs::path(o.out).filename().string(), text);
  out.commit();
  const Map& map = *diagnosis.map;
  std::cout << "wrote " << o.out << ": " << map.landmarks.size() << " landmarks, target " << map.target().id
            << ", " << map.obstacles.size() << " obstacles; origin lat " << decimals(origin.lat_deg, 7)
            << ", lon " << decimals(origin.lon_deg, 7) << "; start at [" << decimals(map.start.shape[0].x, 1)
            << ", " << decimals(map.start.shape[0].y, 1) << "] m\n";
  return std::move(*diagnosis.map);
}

}  // namespace revisit::cli
