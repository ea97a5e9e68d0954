// The map file text of an import (see io/import/import.h).
#include <nlohmann/json.hpp>

#include "revisit/io/import/import.h"

namespace revisit::io::import {
namespace {

using json = nlohmann::ordered_json;

json lonlat(const geodesy::LonLat& g) { return json::array({g.lon_deg, g.lat_deg}); }

/// The map text: top-level members one per line, one landmark or obstacle per line.
std::string map_text(const json& head, const std::vector<json>& landmarks, const json& target,
                     const json& start, const std::vector<json>& obstacles) {
  std::string text = "{\n";
  for (const auto& m : head.items()) text += "  " + json(m.key()).dump() + ": " + m.value().dump() + ",\n";
  const auto list = [&text](const char* key, const std::vector<json>& items) {
    text += std::string("  \"") + key + "\": [";
    for (std::size_t i = 0; i < items.size(); ++i) text += (i == 0 ? "\n    " : ",\n    ") + items[i].dump();
    text += "\n  ],\n";
  };
  list("landmarks", landmarks);
  text += "  \"target\": " + target.dump() + ",\n  \"start\": " + start.dump();
  if (!obstacles.empty()) {
    text += ",\n";
    list("obstacles", obstacles);
    text.erase(text.size() - 2, 1);  // no comma after the last member
  } else {
    text += "\n";
  }
  return text + "}\n";
}

void shape_member(const Charted& c, json& item) {
  if (c.shape.size() == 1) {
    item["lonlat"] = lonlat(c.shape[0]);
  } else {
    json ring = json::array();
    for (const geodesy::LonLat& g : c.shape) ring.push_back(lonlat(g));
    item["lonlat_polygon"] = std::move(ring);
  }
}

json landmark(const Charted& c) {
  json item;
  item["id"] = c.id;
  shape_member(c, item);
  if (c.position_error_m != 0) item["position_error_m"] = c.position_error_m;
  return item;
}

}  // namespace

std::string imported_map_text(const ImportedMap& m, const Charted& target, const std::vector<Charted>& points,
                              const std::vector<Charted>& areas) {
  std::vector<json> landmarks, obstacles;
  for (const Charted& c : points) landmarks.push_back(landmark(c));
  for (const Charted& a : areas) {
    if (m.areas_as_landmarks) {
      landmarks.push_back(landmark(a));
    } else {
      json item;
      item["id"] = a.id;
      shape_member(a, item);
      obstacles.push_back(std::move(item));
    }
  }

  json head;
  head["name"] = m.name;
  head["origin"] = {{"lat", m.origin.lat_deg}, {"lon", m.origin.lon_deg}};
  head["sensor"] = {{"range_min_m", m.sensor.range_min_m},
                    {"range_max_m", m.sensor.range_max_m},
                    {"half_aperture_deg", m.sensor.half_aperture_deg}};
  head["motion"] = {{"heading_error_deg", m.motion.heading_error_deg},
                    {"speed_mps", m.motion.speed_mps},
                    {"speed_error", m.motion.speed_error}};
  if (m.motion.current_mps > 0) head["motion"]["current_mps"] = m.motion.current_mps;
  if (m.motion.max_leg_length_m) head["motion"]["max_leg_length_m"] = *m.motion.max_leg_length_m;
  json start;
  if (m.start_lonlat)
    start["lonlat"] = json::array({m.start_lonlat->lon_deg, m.start_lonlat->lat_deg});
  else if (m.start_m)
    start["point"] = json::array({m.start_m->x, m.start_m->y});
  if (m.start_radius_m != 0) start["radius_m"] = m.start_radius_m;
  return map_text(head, landmarks, landmark(target), start, obstacles);
}

}  // namespace revisit::io::import
