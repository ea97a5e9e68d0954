// The subcommands of the `revisit` executable. Each registers its CLI11 subcommand and sets
// `run` to the function that does the work when that subcommand is chosen.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>

namespace revisit::cli {

/// What the chosen subcommand does; returns the exit code (0 success, 1 no plan / check
/// failed, 2 bad input). Throws revisit::Error for bad input.
using Runner = std::function<int()>;

void add_regmap(CLI::App& app, Runner& run);
void add_backproject(CLI::App& app, Runner& run);
void add_validate(CLI::App& app, Runner& run);
void add_import(CLI::App& app, Runner& run);
void add_pave(CLI::App& app, Runner& run);
void add_check(CLI::App& app, Runner& run);
void add_plan(CLI::App& app, Runner& run);

}  // namespace revisit::cli
