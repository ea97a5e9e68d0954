// revisit::motion::Problem — what a plan answers: a map, and the resolution it is solved at
// (DESIGN.md §2.3, §10). The one owner of the heading grid, the arc tolerance and the margin:
// they are checked here once, and every module reads them from here.
#pragma once

#include <gmpxx.h>

#include "revisit/core/certainty.h"
#include "revisit/core/map.h"
#include "revisit/motion/headings.h"

namespace revisit::motion {

/// The default arc tolerance of the certified polygons, metres: chords and tangents stay
/// within it of the true arcs (DESIGN.md §2.1).
inline constexpr double kDefaultTol_m = 0.01;

/// How finely a problem is solved.
struct Resolution {
  double cell_deg = 2.5;               ///< heading cell width w, degrees; 360 / w whole
  double tol_m = kDefaultTol_m;        ///< arc tolerance of every certified polygon
  double margin_m = kDefaultMargin_m;  ///< how far inside its exact set a guarantee is read
};

/// The checks of the resolution's parameters. Each throws Error about its Parameter (core/
/// error.h), saying what is allowed and why.
void check_tol_m(double tol_m);
void check_margin_m(double margin_m);
/// The exact cell width for `cell_deg` degrees: in [0.1, 45] and, for a grid, dividing 360.
mpq_class exact_cell_width(double cell_deg, bool must_divide_360 = true);

/// A map and its resolution, checked once (throws Error naming the parameter).
class Problem {
 public:
  Problem(Map map, const Resolution& resolution);

  const Map& map() const { return map_; }
  const Resolution& resolution() const { return resolution_; }
  /// The heading grid: cells of the resolution's width, the map's compass error.
  const HeadingGrid& grid() const { return grid_; }
  double tol_m() const { return resolution_.tol_m; }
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
