// revisit::io::import import — charted features exported by other tools (a CSV of points, a GeoJSON
// FeatureCollection of areas) and the map file text made from them (`revisit import-csv`,
// `revisit import-chart`). The text is not judged here: the map reader (io/map/map_reader.h) is
// the judge of what may be written. No CGAL.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "revisit/core/map.h"
#include "revisit/io/geodesy/geo.h"

namespace revisit::io::import {

/// Longest feature id accepted from an imported file (bytes): ids name layers and table rows.
constexpr std::size_t kMaxImportedIdBytes = 200;

/// One charted feature: its id and WGS-84 position (or ring, for an area).
struct Charted {
  std::string id;
  std::vector<geodesy::LonLat> shape;  ///< one position, or an open ring
  std::string where;                   ///< "<file>: line N" or "<file>: features[i]", for messages
  double position_error_m = 0;         ///< written when not 0 (landmarks only)
};

/// The charted points of CSV text (`source` names it in messages): a header row naming lon,
/// lat and id or name, then one feature per row. Throws revisit::Error naming the file, the
/// line and column and the fix for invalid UTF-8, a missing header column, a field that is not
/// a number of degrees, an id with control characters or over kMaxImportedIdBytes, or an id
/// used twice.
std::vector<Charted> parse_csv_points(const std::string& text, const std::string& source);

/// The areas of an RFC 7946 FeatureCollection of Polygon features (exterior rings only; ids
/// from properties.name, else the feature id, else "areaN"). Throws revisit::Error naming
/// `source` and the feature for invalid JSON, a geometry that is not a Polygon, a polygon
/// with holes, or a position that is not [lon, lat].
std::vector<Charted> parse_geojson_areas(const std::string& text, const std::string& source);

/// Reads the GeoJSON areas file at `path` (see parse_geojson_areas).
std::vector<Charted> read_geojson_areas(const std::string& path);

/// Throws revisit::Error naming `where` if `id` holds a control character (NUL, newline, tab …)
/// or is longer than kMaxImportedIdBytes (the message shows only its start).
void check_imported_id(const std::string& id, const std::string& where);

/// What an imported map says besides its features.
struct ImportedMap {
  std::string name;                             ///< the map's name
  GeoOrigin origin;                             ///< the local frame's origin
  std::optional<geodesy::LonLat> start_lonlat;  ///< the start, in WGS-84 degrees …
  std::optional<Vec2> start_m;                  ///< … or in local metres (exactly one of the two)
  double start_radius_m = 0;                    ///< written when not 0
  Sensor sensor;
  Motion motion;
  bool areas_as_landmarks = false;  ///< the areas become landmarks (else obstacles)
};

/// The map file text (top-level members one per line, one landmark or obstacle per line) of
/// `target`, the landmarks `points` and the `areas` (landmarks too, or obstacles).
std::string imported_map_text(const ImportedMap& map, const Charted& target,
                              const std::vector<Charted>& points, const std::vector<Charted>& areas);

}  // namespace revisit::io::import
