// revisit::io::map map reader — reads and validates a map file (DESIGN.md §6) into revisit::Map.
// Strict on purpose: unknown keys, duplicate keys, wrong types, non-finite numbers,
// out-of-range parameters, bad polygons and duplicate ids are all errors, each reported as
// "<file>: <feature path>: <what is wrong>; <how to fix>". Polygons come out counter-clockwise.
// Every problem is found, not only the first: reading goes on past a bad feature (a syntax
// error is the one exception: what follows it cannot be read).
// Positions are local ENU metres ("point", "polygon") or, when the map has an `origin`, WGS-84
// degrees ("lonlat": [lon, lat], "lonlat_polygon": [[lon, lat], …], GeoJSON order), converted
// to local metres through io/geodesy/geo.h's LocalFrame.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "revisit/core/map.h"

namespace revisit::io::map {

/// The outcome of reading a map without throwing: the map when it is valid, else every
/// problem found, each "<file>: <feature>: <what is wrong>; <how to fix>", in file order.
struct MapDiagnosis {
  std::optional<Map> map;             ///< set if and only if `problems` is empty
  std::vector<std::string> problems;  ///< one line each
};

/// Reads the map file at `path` (JSON); throws revisit::Error if it cannot be read or is not
/// a valid map, with every problem in the message, one per line (see MapDiagnosis).
Map read_map(const std::string& path);

/// Parses a map from JSON text; `source` names it in error messages (usually the file path)
/// and is stored in Map::source. Throws revisit::Error listing every problem, one per line.
Map parse_map(const std::string& json_text, const std::string& source);

/// Like read_map, but returns the problems instead of throwing (for `revisit validate`).
MapDiagnosis diagnose_map(const std::string& path);

/// Like parse_map, but returns the problems instead of throwing.
MapDiagnosis diagnose_map_text(const std::string& json_text, const std::string& source);

}  // namespace revisit::io::map
