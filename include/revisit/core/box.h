// revisit::Box — the one axis-aligned box type: the paver's cells, bounding boxes, the motion
// module's reach and leg boxes, figure frames. Doubles; a box is a report or a sound
// prefilter, never a proof on its own (where a box decides, its use states the rounding).
#pragma once

#include <algorithm>
#include <cmath>

namespace revisit {

/// An axis-aligned closed box of the plane, metres (local ENU: x East, y North);
/// xmin ≤ xmax and ymin ≤ ymax unless it is empty().
/// A brace list gives the ranges, {xmin, xmax, ymin, ymax}; corners() takes the corners.
struct Box {
  double xmin = 0;
  double xmax = 0;
  double ymin = 0;
  double ymax = 0;

  /// From the lower-left corner (xmin, ymin) and the upper-right one (xmax, ymax).
  static Box corners(double xmin, double ymin, double xmax, double ymax) { return {xmin, xmax, ymin, ymax}; }
  /// The empty box: grows to exactly what extend() or merge() give it.
  static Box empty() { return {HUGE_VAL, -HUGE_VAL, HUGE_VAL, -HUGE_VAL}; }
  bool is_empty() const { return !(xmin <= xmax && ymin <= ymax); }
  /// Side along x, metres (rounded to nearest: for reports and bisection choices only).
  double width() const { return xmax - xmin; }
  /// Side along y, metres (rounded to nearest: for reports and bisection choices only).
  double height() const { return ymax - ymin; }
  /// Largest side, metres.
  double max_side() const { return width() > height() ? width() : height(); }
  /// Area, m² (rounded to nearest: for reports, never for a proof).
  double area() const { return width() * height(); }
  /// Exact equality of the four endpoints.
  bool operator==(const Box& o) const {
    return xmin == o.xmin && xmax == o.xmax && ymin == o.ymin && ymax == o.ymax;
  }
  /// The box grown by m on every side.
  Box grown(double m) const { return {xmin - m, xmax + m, ymin - m, ymax + m}; }
  /// Grows the box to hold the square of half-side m around (x, y).
  void extend(double x, double y, double m = 0) {
    xmin = std::min(xmin, x - m);
    xmax = std::max(xmax, x + m);
    ymin = std::min(ymin, y - m);
    ymax = std::max(ymax, y + m);
  }
  /// True if b lies within this box (closed).
  bool contains(const Box& b) const {
    return xmin <= b.xmin && ymin <= b.ymin && b.xmax <= xmax && b.ymax <= ymax;
  }
};

/// The smallest box holding both.
inline Box merge(const Box& a, const Box& b) {
  return {std::min(a.xmin, b.xmin), std::max(a.xmax, b.xmax), std::min(a.ymin, b.ymin),
          std::max(a.ymax, b.ymax)};
}

/// True if the closed boxes meet.
inline bool overlap(const Box& a, const Box& b) {
  return a.xmin <= b.xmax && b.xmin <= a.xmax && a.ymin <= b.ymax && b.ymin <= a.ymax;
}

}  // namespace revisit
