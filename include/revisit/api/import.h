// revisit api import — the one maker of an imported map (import-csv and import-chart, and
// revisit::import_chart): the target found among the points, the text made (io/import/import.h) and
// judged by the map reader. Not installed: the command line and src/api use it.
#pragma once

#include <string>
#include <vector>

#include "revisit/io/import/import.h"
#include "revisit/revisit.h"

namespace revisit::api {

/// Throws revisit::Error for a bad areas_as, not exactly one of start_lonlat / start_m, or a
/// name that is not a file name (a '/', . or ..), named as the flag --name.
void check_map_settings(const MapSettings& settings);

/// The judged map text of `points` (the target among them, found by `settings.target`) and
/// `areas` around `origin`: `source` names the input in messages, `what` a feature of it
/// ("row"), `default_name` the map name when settings.name is empty, `map_file` the map in
/// the map reader's messages. Throws revisit::Error (every problem listed) for an invalid map.
ChartResult imported_map(const MapSettings& settings, const GeoOrigin& origin,
                         std::vector<io::import::Charted> points,
                         const std::vector<io::import::Charted>& areas, const std::string& source,
                         const std::string& what, const std::string& default_name,
                         const std::string& map_file);

}  // namespace revisit::api
