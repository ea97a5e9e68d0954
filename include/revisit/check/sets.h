// revisit::check sets — the sets `revisit pave` and `revisit check` work on, each built twice
// from the same map and parameters: as the certified polygon pair of the CGAL modules, and
// as box tests written from the definitions (interval module). One place defines what each
// --set means, so the command line and the test catalogue check the same thing.
//
// Angles: user headings in degrees clockwise from North (heading_deg); internally degrees
// counter-clockwise from East (θ = 90° − heading_deg). Metres, local ENU.
#pragma once

#include <string>
#include <vector>

#include "revisit/core/certainty.h"
#include "revisit/core/kernel.h"
#include "revisit/core/map.h"
#include "revisit/interval/box_tests.h"
#include "revisit/interval/paver.h"
#include "revisit/motion/problem.h"

namespace revisit::check {

/// The kinds of sets (the values of --set).
enum class SetKind { Visibility, Regmap, A2d, Back, Wback, Backf };

/// The kind named `name` (visibility, regmap, a2d, back, wback, backf); throws revisit::Error.
SetKind parse_set_kind(const std::string& name);
/// The --set name of a kind.
std::string set_kind_name(SetKind kind);

/// What to build (the set arguments of `revisit pave` / `revisit check`).
struct SetQuery {
  SetKind kind = SetKind::Visibility;
  std::string landmark;         ///< regmap, a2d: the landmark (or target) id
  std::string to;               ///< back, wback, backf: the goal landmark id
  std::string from;             ///< backf: the departure landmark id (empty: the start)
  double heading_deg = 0;       ///< user heading, degrees clockwise from North
  double cell_deg = 2.5;        ///< heading cell width, degrees (divides 360 for back/wback/backf)
  std::optional<double> tol_m;  ///< polygon arc tolerance, metres (nothing: motion::default_tol_m)
};

/// A set X written from its definition: a name and a box test (Inside ⊆ X, Outside ∩ X = ∅).
struct Reference {
  std::string name;
  interval::BoxTest test;
};

/// The resolved set: its description, the internal angles used, the reference sets (each X
/// must satisfy polygons.inner ⊆ X ⊆ polygons.outer) and a paving domain (metres) that
/// contains the sets of interest.
struct SetProblem {
  SetQuery query;
  std::string description;                   ///< one line, for reports
  double theta_deg = 0;                      ///< internal angle used (the commanded heading)
  double heading_deg = 0;                    ///< the user heading actually used (commanded heading)
  std::vector<interval::HeadingCell> cells;  ///< the cells (one for regmap, the cone's cells)
  double reach_m = 0;                        ///< ray length (back, wback, backf)
  std::vector<Reference> references;
  interval::Box domain;
};

/// Builds the references and the domain (cheap: no polygon computed). Throws revisit::Error
/// on unknown ids, a missing --landmark / --to, a heading that is not an exact double after
/// conversion, a bad cell width.
SetProblem build_references(const Map& map, const SetQuery& query);

/// The certified polygon pair of the set (CGAL; the slow part). inner ⊆ every reference ⊆
/// outer is what the cross-check tests.
InOut<PolygonSet> build_polygons(const Map& map, const SetProblem& problem);

/// The text of `revisit pave/check --help` describing each --set (also in README.md).
std::string set_help();

}  // namespace revisit::check
