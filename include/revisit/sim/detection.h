// revisit::sim detection — the raw sensor model of eq. 3 in doubles, and first-detection times
// along a straight course (DESIGN.md §5). No CGAL and no polygon sets: this module shares
// nothing with the certified code but the parsed map, so that it can catch its bugs.
//
// Frame: local ENU metres; angles are internal (radians counter-clockwise from East, the
// paper's θ); the sonar looks along the course. A course is x(t) = origin + t·u(θ), t in metres
// travelled (speed only changes *when*, never *whether*, DESIGN.md §2.3).
//
// First detection of a region B (a point, a simple polygon, either dilated by a disk) is the
// first t ≥ 0 at which the moving sector V(x(t), θ) meets B. It is computed from contact
// events, not by stepping in time: unless the sets already meet at t = 0, their first contact
// is a touching of their boundaries, at a point that is an end point of a boundary piece of one
// of them (a sector corner on an edge or arc of B, a vertex of B on a radial edge or an arc of
// the sector) or interior to a piece of each (then the two pieces are tangent: an arc and an
// edge, or two arcs; two edges touching in their interiors are parallel and their end points
// touch at the same time). Each case is a linear or quadratic equation in t, solved in closed
// form; a root counts only if its contact point lies on both pieces. The first contact is the
// smallest such root: no touching can be skipped, whatever the time scale.
#pragma once

#include <array>
#include <limits>
#include <vector>

#include "revisit/core/map.h"
#include "revisit/core/plain_polygon.h"

namespace revisit::sim {

/// "Never detected": an infinite distance along the course.
inline constexpr double kNever = std::numeric_limits<double>::infinity();

/// The FLS of eq. 3 in internal units: ranges in metres, half aperture θ3 in radians
/// (θ3 ≥ π is the range-only ring).
struct Sonar {
  double range_min_m = 0;
  double range_max_m = 0;
  double half_aperture_rad = 0;
};

/// The sonar of a map's sensor block (half_aperture_deg converted to radians).
Sonar sonar_of(const Sensor& sensor);

/// The range-only ring [Rmin, Rmax] of the same sonar (θ3 = π): method 2's departure sensor.
Sonar ring_of(const Sonar& sonar);

/// A straight course in local metres from `origin` along the internal angle `theta_rad`. In
/// a current the vehicle's heading, along which the sonar looks, differs from its course over
/// the ground by `drift_rad` (DESIGN.md §2.7); in still water the two are one.
struct Course {
  Vec2 origin;
  double theta_rad = 0;  ///< the course over the ground, radians counter-clockwise from East
  double drift_rad = 0;  ///< heading − course: the sonar's axis is theta_rad + drift_rad
  /// The sonar's axis, the vehicle's heading.
  double sonar_rad() const { return theta_rad + drift_rad; }
  /// The unit vector u(θ).
  Vec2 direction() const;
  /// The position after `t_m` metres.
  Vec2 at(double t_m) const;
};

/// True if z ∈ V(x, θ) (eq. 3, closed): |z − x| ∈ [Rmin, Rmax] and |bearing(z − x) − θ| ≤ θ3.
bool sees_point(const Sonar& sonar, const Vec2& x, double theta_rad, const Vec2& z);

/// True if V(x, θ) meets `shape` (one point, or a simple polygon as an open ring) dilated by
/// the disk of radius `dilation_m` ≥ 0 (metres).
bool sees_region(const Sonar& sonar, const Vec2& x, double theta_rad, const std::vector<Vec2>& shape,
                 double dilation_m = 0);

/// {t ≥ 0 : b ∈ V(x(t), θ)} for a point b, in closed form: at most two closed intervals of
/// metres along the course, in increasing order (the second only for θ3 > 90°). For a course
/// without drift only (throws std::logic_error otherwise).
std::vector<std::array<double, 2>> detection_intervals(const Sonar& sonar, const Course& course,
                                                       const Vec2& b);

/// First t ≥ 0 (metres along the course) at which the point b is in V(x(t), θ); kNever if
/// never (closed form).
double first_detection(const Sonar& sonar, const Course& course, const Vec2& b);

/// First t ≥ 0 (metres) at which V(x(t), θ) meets `shape` (a point or a simple polygon, open
/// ring, any orientation) dilated by the disk of radius `dilation_m` ≥ 0; kNever if never.
/// Exact contact events (see the file comment), up to double rounding.
double first_detection(const Sonar& sonar, const Course& course, const std::vector<Vec2>& shape,
                       double dilation_m = 0);

/// First t ≥ 0 (metres) at which the course point lies in the closed polygon (0 if it starts
/// inside or on it); kNever if never.
double first_entry(const Course& course, const std::vector<Vec2>& polygon);

/// Distance from p to the closed polygon (0 inside), metres.
double distance_to_polygon(const std::vector<Vec2>& polygon, const Vec2& p);

/// The outline of V(x, θ) for figures only: arcs sampled every `step_deg` degrees or finer.
std::vector<Vec2> sector_outline(const Sonar& sonar, const Vec2& x, double theta_rad, double step_deg = 2);

}  // namespace revisit::sim
