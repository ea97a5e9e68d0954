// The GeoJSON areas of `revisit import-csv --areas` (see io/import/import.h).
#include <nlohmann/json.hpp>

#include "revisit/core/error.h"
#include "revisit/io/files/user_file.h"
#include "revisit/io/import/import.h"

namespace revisit::io::import {

namespace {

using json = nlohmann::ordered_json;

}  // namespace

std::vector<Charted> parse_geojson_areas(const std::string& text, const std::string& path) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {
    throw Error(path + ": invalid JSON (" + files::printable(e.what(), 300) +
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

std::vector<Charted> read_geojson_areas(const std::string& path) {
  return parse_geojson_areas(files::read_user_file(path, "GeoJSON areas file", files::kMaxMapBytes), path);
}

}  // namespace revisit::io::import
