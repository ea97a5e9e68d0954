// What the import commands share (import-csv, import-chart): the sensor, motion, start and
// output options, and the writing of the map file — its text made by io/import/import.h, judged by
// the map reader, written atomically. No CGAL.
#pragma once

#include <CLI/CLI.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "revisit/core/map.h"
#include "revisit/io/files/output.h"
#include "revisit/io/geodesy/geo.h"
#include "revisit/io/import/import.h"
#include "revisit/revisit.h"

namespace revisit::cli {

/// The options of a map made from a chart, other than where the features come from: the front
/// door's MapSettings and the map file to write.
struct MapOptions : MapSettings {
  std::string out;
};

/// Registers --out, --start-lonlat, --start-m, --start-radius-m, --areas-as and the sensor and
/// motion options on `sub` (each command adds its own --target, --name and sources).
void add_map_options(CLI::App& sub, MapOptions& o);

/// Throws revisit::Error for a bad --areas-as, not exactly one of --start-lonlat / --start-m, or
/// a --name with '/' (or . or ..).
void check_map_options(const MapOptions& o);

/// Throws revisit::Error if `out` names the same file as the input `input` (given as `flag`):
/// writing the map would destroy the chart export it is made from.
void refuse_overwriting_input(const std::string& out, const std::string& input, const std::string& flag);

/// The folder of the map file `o.out`, opened before any work by the one output rule
/// (io/files/output.h): a folder, a device, a FIFO or a link at `o.out` is refused, a name too long
/// too, and an earlier map of that name is removed if the import fails. Throws revisit::Error.
std::unique_ptr<io::files::OutputDir> open_map_output(const MapOptions& o);

/// Makes the map file `o.out` (in `out`, from open_map_output) from `points` (the target among them, found by
/// `o.target`) and `areas` (obstacles, or landmarks with --areas-as landmarks) around `origin`; `source`
/// names the input in messages, `what` a feature of it ("row"), `default_name` the map name when
/// --name is not given. The map reader judges the text first: nothing is written unless the
/// map is valid. Prints one line on stdout; returns the map as read back. Throws revisit::Error.
Map write_imported_map(const MapOptions& o, io::files::OutputDir& out, const GeoOrigin& origin,
                       std::vector<io::import::Charted> points, const std::vector<io::import::Charted>& areas,
                       const std::string& source, const std::string& what, const std::string& default_name);

}  // namespace revisit::cli
