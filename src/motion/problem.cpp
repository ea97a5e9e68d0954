#include "revisit/motion/problem.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include "revisit/core/error.h"
#include "revisit/core/units.h"

namespace revisit::motion {
namespace {

// Below 0.1 mm the certified arcs need ever more segments (1 / sqrt(tol)) for no better plan.
constexpr double kMinTol_m = 1e-4;
// At most half a metre: the forbidden-landmark selections look a metre around each leg.
constexpr double kMaxMargin_m = 0.5;

std::string shortest(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

}  // namespace

void check_tol_m(double tol_m) {
  if (!(tol_m >= kMinTol_m && tol_m < 1))
    throw Error(
        Parameter{"tol_m"},
        "must be in [0.0001, 1) metres (got " + shortest(tol_m) +
            "); below 0.1 mm the certified arcs need ever more segments (1 / sqrt(tol)) for no "
            "better plan; leave it out for the default (0.01, or range_max_m / 1500 for a longer sonar)");
}

void check_margin_m(double margin_m) {
  if (!(margin_m > 0 && margin_m <= kMaxMargin_m))
    throw Error(Parameter{"margin_m"},
                "must be in (0, 0.5] metres (a guarantee is never read on a boundary: 0 is not allowed)");
}

void check_relocation_error_m(double v) {
  if (!(v >= 0 && v <= kMaxRelocationError_m))
    throw Error(
        Parameter{"relocation_error_m"},
        "must be in [0, 1000] metres (got " + shortest(v) +
            "); it is the radius of the position error after a relocation, less than a sonar's range");
  if (v > 0 && v < 1e-6)
    throw Error(Parameter{"relocation_error_m"},
                shortest(v) +
                    " is more than 0 but below 1e-6 m; give 0, or at least 1e-6 m (arcs of a smaller radius "
                    "cannot be certified)");
}

mpq_class exact_cell_width(double cell_deg, bool must_divide_360) {
  if (!std::isfinite(cell_deg) || cell_deg <= 0 || cell_deg > 45)
    throw Error(Parameter{"cell_deg"}, "must be a number of degrees in [0.1, 45] (got " + shortest(cell_deg) +
                                           "); use e.g. 1, 2.5 or 5");
  if (cell_deg < 0.1)
    throw Error(
        Parameter{"cell_deg"},
        "must be a number of degrees in [0.1, 45] (got " + shortest(cell_deg) +
            "); finer cells only multiply the work (360 / cell slices per landmark) without a better plan "
            "than the compass error allows; use e.g. 1, 2.5 or 5");
  const mpq_class w(cell_deg);  // exact: every finite double is a rational
  if (must_divide_360 && mpq_class(mpq_class(360) / w).get_den() != 1)
    throw Error(Parameter{"cell_deg"},
                shortest(cell_deg) + " does not divide 360; use e.g. 1, 1.25, 2.5 or 5");
  return w;
}

double default_tol_m(const Sensor& sensor) {
  return std::min(0.5, std::max(kDefaultTol_m, sensor.range_max_m / 1500));
}

namespace {

Resolution resolved(const Map& map, Resolution r) {
  if (!r.tol_m) r.tol_m = default_tol_m(map.sensor);
  return r;
}

HeadingGrid checked_grid(const Map& map, const Resolution& r) {
  check_tol_m(*r.tol_m);
  check_margin_m(r.margin_m);
  check_current_mps(map.motion);
  return HeadingGrid(exact_cell_width(r.cell_deg), mpq_class(map.motion.heading_error_deg),
                     map.motion.drift_deg());
}

}  // namespace

Problem::Problem(Map map, const Resolution& resolution)
    : map_(std::move(map)), resolution_(resolved(map_, resolution)), grid_(checked_grid(map_, resolution_)) {}

long Problem::nearest_cell(double heading_deg) const {
  return grid_.nearest_cell(internal_angle_deg(heading_deg));
}

double Problem::heading_deg(long k) const { return heading_deg_from_internal(grid_.commanded_deg(k)); }

}  // namespace revisit::motion
