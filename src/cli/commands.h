// The subcommands of the `revisit` executable. Each registers its CLI11 subcommand and sets
// `run` to the function that does the work when that subcommand is chosen.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "revisit/core/map.h"
#include "revisit/io/layers/geojson.h"
#include "revisit/io/plan/plan_file.h"
#include "revisit/sim/dive.h"

namespace revisit::cli {

/// What the chosen subcommand does; returns the exit code (0 success, 1 no plan / check
/// failed, 2 bad input). Throws revisit::Error for bad input.
using Runner = std::function<int()>;

void add_regmap(CLI::App& app, Runner& run);
void add_backproject(CLI::App& app, Runner& run);
void add_validate(CLI::App& app, Runner& run);
void add_import(CLI::App& app, Runner& run);
void add_import_chart(CLI::App& app, Runner& run);
void add_export(CLI::App& app, Runner& run);
void add_pave(CLI::App& app, Runner& run);
void add_check(CLI::App& app, Runner& run);
void add_plan(CLI::App& app, Runner& run);
void add_launch(CLI::App& app, Runner& run);
void add_simulate(CLI::App& app, Runner& run);
void add_campaign(CLI::App& app, Runner& run);

/// Simulates the plan file `plan_path` on `map` (read from `map_path`, named in messages),
/// `samples` trajectories per leg from `seed`; prints the per-leg report and every leg's first
/// failure, writes simulate.svg and the trajectory layers into `out_dir`. Returns 0 if no
/// trajectory fails, 1 otherwise (or if the file holds no plan); throws revisit::Error for a
/// plan file that does not match the map. Every trajectory meets a current of `current_mps`
/// (default: the one the plan is certified for, plan.json's parameters.motion.current_mps).
int simulate_plan_file(const Map& map, const std::string& map_path, const std::string& plan_path, int samples,
                       std::uint64_t seed, const std::string& out_dir,
                       std::optional<double> current_mps = {});

/// Dives flown for a picture: layer "track" (one line per leg flown: dive, leg, from, to,
/// heading_deg, speed_mps (the dive's), bias_deg, label ok|failure, failure) and layer "relocation" (from a
/// detection to where the next leg started), for the dives `report` kept.
io::layers::FeatureCollection dive_layers(const Map& map, const io::plan::PlanFile& plan,
                                          const sim::DiveReport& report);

}  // namespace revisit::cli
