// revisit::io map reader — reads and validates a map file (DESIGN.md §6) into revisit::Map.
// Strict on purpose: unknown keys, duplicate keys, wrong types, non-finite numbers,
// out-of-range parameters, bad polygons and duplicate ids are all errors, each reported as
// "<file>: <feature path>: <what is wrong>; <how to fix>". Polygons come out counter-clockwise.
#pragma once

#include <string>

#include "revisit/core/map.h"

namespace revisit::io {

/// Reads the map file at `path` (JSON, local ENU metres); throws revisit::Error naming the
/// file and the feature if it cannot be read or is not a valid map.
Map read_map(const std::string& path);

/// Parses a map from JSON text; `source` names it in error messages (usually the file path)
/// and is stored in Map::source. Throws revisit::Error on any problem.
Map parse_map(const std::string& json_text, const std::string& source);

}  // namespace revisit::io
