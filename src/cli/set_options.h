// The set arguments shared by `revisit pave` and `revisit check` (--set, --landmark, --to,
// --from, --heading-deg, --cell-deg, --eps), and the paving outputs both commands write.
#pragma once

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "revisit/check/sets.h"
#include "revisit/interval/paver.h"
#include "revisit/io/layers/geojson.h"
#include "revisit/io/layers/svg.h"

namespace revisit::cli {

/// Options of a set (see check::set_help()); eps in metres, angles in degrees.
struct SetOptions {
  std::string map;
  std::string set;
  std::string landmark;
  std::string to;
  std::string from;
  double heading_deg = 0;
  double cell_deg = 2.5;
  double eps = 0;
  std::optional<double> tol_m;  // nothing: motion::default_tol_m
  std::string out;
};

/// Registers the set arguments on a subcommand (eps is added by the caller).
void add_set_options(CLI::App* sub, SetOptions& o);

/// The query of the options; throws revisit::Error for a bad --set or flags it does not use.
check::SetQuery to_query(const SetOptions& o);

/// A positive, finite --eps (metres); throws revisit::Error otherwise.
double checked_eps(double eps);

/// The file stem of a reference's paving: `paving-<set>` or `paving-<set>-<reference>`.
std::string paving_stem(const check::SetProblem& p, const check::Reference& r);

/// Adds a paving to a GeoJSON collection: one MultiPolygon of boxes per label (in, out,
/// boundary) with layer "paving".
void add_paving_features(io::layers::FeatureCollection& layers, const interval::Paving& paving,
                         const std::string& set, const std::string& reference, double eps);

/// Draws a paving like the paper: Inside light grey, Unknown dark grey, Outside white.
void draw_paving(io::layers::SvgFigure& fig, const interval::Paving& paving);

/// The legend entries of draw_paving.
void add_paving_legend(io::layers::SvgFigure& fig);

}  // namespace revisit::cli
