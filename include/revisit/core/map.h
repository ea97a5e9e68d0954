// revisit::Map — the parsed map file (DESIGN.md §6), plain values, no CGAL.
// Shared by every module, including the CGAL-free `interval` and `sim` modules.
// Coordinates are local ENU metres (x East, y North); angles are as the user gives them
// (degrees, headings clockwise from North). Conversions to internal angles live in io.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace revisit {

/// A point of the local frame, metres (x East, y North).
struct Vec2 {
  double x = 0;
  double y = 0;
};

/// Forward-looking sonar of eq. 3. `half_aperture_deg` is the HALF width θ3 (ROS and IMC
/// give the full width).
struct Sensor {
  double range_min_m = 0;
  double range_max_m = 0;
  double half_aperture_deg = 0;
};

/// Straight-line motion with a constant heading error δ ∈ [−α, α], an uncertain speed through
/// the water and an unknown current of bounded magnitude (DESIGN.md §2.7): the vehicle holds a
/// heading θ, moves at v·u(θ) + w over the ground, |w| ≤ c, and its sonar looks along θ.
struct Motion {
  double heading_error_deg = 0;            ///< α, the half width
  double speed_mps = 1;                    ///< commanded speed v_d through the water
  double speed_error = 0;                  ///< α_v: speed ∈ v_d·[1 − α_v, 1 + α_v]
  std::optional<double> max_leg_length_m;  ///< unbounded when absent (the paper)
  double current_mps = 0;                  ///< c: the current's largest magnitude (constant in a leg)

  /// The slowest speed through the water, v_d·(1 − α_v).
  double slowest_speed_mps() const { return speed_mps * (1 - speed_error); }
  /// The ground speeds |v·u(θ) + w| lie in [v_min − c, v_max + c].
  double slowest_ground_speed_mps() const { return slowest_speed_mps() - current_mps; }
  double fastest_ground_speed_mps() const { return speed_mps * (1 + speed_error) + current_mps; }
  /// β = asin(c / v_min), degrees: the largest angle between the heading and the course
  /// (rounded up by a relative 1e-12 and 1e-12° for the doubles, so never below the truth).
  double drift_deg() const;
};

/// Throws Error about Parameter "current_mps" unless 0 ≤ c < v_min (finite): with c ≥ v_min a
/// current against the heading may stop the vehicle, and no leg can be certified.
void check_current_mps(const Motion& motion);

/// A charted landmark: a point (one vertex) or a simple polygon (counter-clockwise, ≥ 3
/// vertices), optionally with a position error radius around its charted position.
struct Landmark {
  std::string id;
  std::vector<Vec2> shape;      ///< one point, or the polygon's vertices (CCW)
  double position_error_m = 0;  ///< true position anywhere within this radius
  bool is_point() const { return shape.size() == 1; }
};

/// Geodetic origin of the local frame (WGS-84 degrees).
struct GeoOrigin {
  double lat_deg = 0;
  double lon_deg = 0;
};

/// The start: a point with an optional uncertainty radius, or a polygon.
struct Start {
  std::vector<Vec2> shape;  ///< one point, or a polygon (CCW)
  double radius_m = 0;      ///< for a point start: uncertainty disk radius
  bool is_point() const { return shape.size() == 1; }
};

/// An area the vehicle must not cross (a polygon, CCW).
struct Obstacle {
  std::string id;
  std::vector<Vec2> polygon;
};

/// The whole map file.
struct Map {
  std::string name;
  std::string source;  ///< file it was read from (for error messages)
  std::optional<GeoOrigin> origin;
  Sensor sensor;
  Motion motion;
  std::vector<Landmark> landmarks;
  /// The target (map key `target`), or the targets of a tour (key `targets`), in the map's
  /// order; never empty. Every target is a landmark for the legs that do not end at it.
  std::vector<Landmark> targets = std::vector<Landmark>(1);
  Start start;
  std::vector<Obstacle> obstacles;

  /// The (first) target.
  Landmark& target() { return targets.front(); }
  const Landmark& target() const { return targets.front(); }
  /// A tour: the map gives several targets to revisit in one dive.
  bool is_tour() const { return targets.size() > 1; }

  /// The landmark (or a target) with this id; throws revisit::Error if there is none.
  const Landmark& landmark(const std::string& id) const;
};

}  // namespace revisit
