// revisit import-csv: turns a chart export (a CSV of charted point features, optionally a
// GeoJSON of areas) into a map file, so that a user can plan on their own chart.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "commands.h"
#include "csv_points.h"
#include "import_map.h"
#include "revisit/core/error.h"
#include "revisit/io/geo.h"
#include "revisit/io/user_file.h"

namespace revisit::cli {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

struct ImportOptions {
  std::string csv;
  std::optional<double> origin_lat, origin_lon;
  std::string areas;
  double position_error_m = 0;
  MapOptions map;
};

/// The areas of an RFC 7946 FeatureCollection of Polygon features (exterior rings only).
std::vector<Charted> read_areas(const std::string& path) {
  const std::string text = io::read_user_file(path, "GeoJSON areas file", io::kMaxMapBytes);
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {
    throw Error(path + ": invalid JSON (" + io::printable(e.what(), 300) +
                "); give a GeoJSON FeatureCollection (UTF-8)");
  }
  if (!doc.is_object() || doc.value("type", "") != "FeatureCollection" || !doc.contains("features") ||
      !doc["features"].is_array())
    throw Error(
        path +
        ": not a GeoJSON FeatureCollection; give {\"type\": \"FeatureCollection\", \"features\": [...]}");
  std::vector<Charted> areas;
  for (std::size_t i = 0; i < doc["features"].size(); ++i) {
    const json& f = doc["features"][i];
    Charted c;
    c.where = path + ": features[" + std::to_string(i) + "]";
    const json* properties =
        f.contains("properties") && f["properties"].is_object() ? &f["properties"] : nullptr;
    if (properties && properties->contains("name") && (*properties)["name"].is_string())
      c.id = (*properties)["name"];
    else if (f.contains("id") && f["id"].is_string())
      c.id = f["id"];
    else
      c.id = "area" + std::to_string(i + 1);
    check_imported_id(c.id, c.where);
    const json& g = f.contains("geometry") ? f["geometry"] : json();
    if (!g.is_object() || g.value("type", "") != "Polygon" || !g.contains("coordinates") ||
        !g["coordinates"].is_array() || g["coordinates"].empty())
      throw Error(c.where + " (" + c.id +
                  "): geometry is not a Polygon; give each area as a GeoJSON Polygon");
    if (g["coordinates"].size() > 1)
      throw Error(c.where + " (" + c.id +
                  "): the polygon has holes, which map polygons cannot have; "
                  "export the exterior ring only, or split the area");
    for (const json& p : g["coordinates"][0]) {
      if (!p.is_array() || p.size() < 2 || !p[0].is_number() || !p[1].is_number())
        throw Error(c.where + " (" + c.id + "): a position is not [lon, lat]; give numbers in degrees");
      c.shape.push_back({p[0].get<double>(), p[1].get<double>()});
    }
    // RFC 7946 rings repeat the first position at the end; map polygons must not.
    if (c.shape.size() >= 2 && c.shape.front().lon_deg == c.shape.back().lon_deg &&
        c.shape.front().lat_deg == c.shape.back().lat_deg)
      c.shape.pop_back();
    areas.push_back(std::move(c));
  }
  return areas;
}

int run_import(const ImportOptions& o) {
  check_map_options(o.map);
  refuse_overwriting_input(o.map.out, o.csv, "csv");
  if (!o.areas.empty()) refuse_overwriting_input(o.map.out, o.areas, "--areas");
  std::vector<Charted> points =
      parse_csv_points(io::read_user_file(o.csv, "CSV file", io::kMaxMapBytes), o.csv);
  const std::vector<Charted> areas = o.areas.empty() ? std::vector<Charted>{} : read_areas(o.areas);
  for (Charted& c : points) c.position_error_m = o.position_error_m;

  // Default origin: the south-west corner of the charted points, so local metres are positive.
  GeoOrigin origin;
  origin.lat_deg = o.origin_lat.value_or(HUGE_VAL);
  origin.lon_deg = o.origin_lon.value_or(HUGE_VAL);
  for (const Charted& c : points) {
    if (!o.origin_lat) origin.lat_deg = std::min(origin.lat_deg, c.shape[0].lat_deg);
    if (!o.origin_lon) origin.lon_deg = std::min(origin.lon_deg, c.shape[0].lon_deg);
  }
  const io::LocalFrame frame(origin);  // throws for a bad --origin-lat/--origin-lon
  write_imported_map(o.map, origin, std::move(points), areas, o.csv, "row", fs::path(o.csv).stem().string());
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
