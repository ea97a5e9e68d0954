// revisit::motion::Problem — what a plan answers: a map, and the resolution it is solved at
// (DESIGN.md §2.3, §10). The one owner of the heading grid, the arc tolerance and the margin:
// they are checked here once, and every module reads them from here.
#pragma once

#include <optional>

#include <gmpxx.h>

#include "revisit/core/certainty.h"
#include "revisit/core/map.h"
#include "revisit/motion/headings.h"

namespace revisit::motion {

/// The default arc tolerance of the certified polygons, metres, for sonars up to 15 m (the
/// paper's): chords and tangents stay within it of the true arcs (DESIGN.md §2.1).
inline constexpr double kDefaultTol_m = 0.01;

/// The default arc tolerance for `sensor`: kDefaultTol_m, or range_max_m / 1500 (the paper
/// sonar's ratio) when that is larger, at most 0.5 m. An arc then has as many vertices
/// whatever the sonar's range: a 100 m imaging sonar's arcs within 6.7 cm — far below its
/// position and heading errors — instead of 1 cm, at a third of the vertices and half the
/// plan time.
double default_tol_m(const Sensor& sensor);

/// How finely a problem is solved.
struct Resolution {
  double cell_deg = 2.5;               ///< heading cell width w, degrees; 360 / w whole
  std::optional<double> tol_m;         ///< arc tolerance of every polygon (nothing: default_tol_m)
  double margin_m = kDefaultMargin_m;  ///< how far inside its exact set a guarantee is read
};

/// The checks of the resolution's parameters. Each throws Error about its Parameter (core/
/// error.h), saying what is allowed and why.
void check_tol_m(double tol_m);
void check_margin_m(double margin_m);
/// Largest relocation error radius, metres.
inline constexpr double kMaxRelocationError_m = 1000;
/// 0, or in [1e-6, 1000] metres (arcs of a smaller radius cannot be certified).
void check_relocation_error_m(double relocation_error_m);
/// The exact cell width for `cell_deg` degrees: in [0.1, 45] and, for a grid, dividing 360.
mpq_class exact_cell_width(double cell_deg, bool must_divide_360 = true);

/// A map and its resolution, checked once (throws Error naming the parameter).
class Problem {
 public:
  Problem(Map map, const Resolution& resolution);

  const Map& map() const { return map_; }
  const Resolution& resolution() const { return resolution_; }  ///< with its tol_m set
  /// The heading grid: cells of the resolution's width, the map's compass error.
  const HeadingGrid& grid() const { return grid_; }
  /// The arc tolerance: the resolution's, or default_tol_m of the map's sensor.
  double tol_m() const { return *resolution_.tol_m; }
  double margin_m() const { return resolution_.margin_m; }
  /// The cell whose commanded heading is nearest `heading_deg` (a compass heading, degrees
  /// clockwise from North; exact as given).
  long nearest_cell(double heading_deg) const;
  /// The commanded compass heading of cell k, degrees clockwise from North in [0, 360).
  double heading_deg(long k) const;

 private:
  Map map_;
  Resolution resolution_;
  HeadingGrid grid_;
};

}  // namespace revisit::motion
