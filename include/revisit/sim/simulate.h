// revisit::sim Monte Carlo validation of a plan (DESIGN.md §5, paper Fig. 9): for each leg,
// departure points in its departure set and heading errors δ ∈ [−α, α] (both extremes always),
// a straight course at θd + δ, and the raw sensor model of eq. 3 (sim/detection.h) decides what
// the sonar detects first. A trajectory is good when the FIRST landmark detected is the leg's
// goal (a tie, or another landmark at t = 0, is a failure), no obstacle is entered before that,
// the detection happens within max_leg_length_m (if set), and (method 1) the departure landmark
// is seen at departure (method 2: it is within the range-only ring). Forbidden landmarks are
// all but the departure landmark and the goal, the target included when it is not the goal.
// Any failure is a bug in a certified set: nothing here is loosened to make a plan pass.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "revisit/core/map.h"
#include "revisit/io/plan/plan_file.h"
#include "revisit/sim/detection.h"

namespace revisit::sim {

/// Detection times closer than this (metres along the course) count as a tie: a failure. It
/// only makes the check stricter than exact equality.
inline constexpr double kTieTolerance_m = 1e-9;

/// Earliest first detection over the true positions of the landmark (a forbidden landmark
/// counts as soon as some position in its error disk may be seen): exact (the shape dilated by
/// its position error), metres along the course.
double earliest_detection(const Sonar& sonar, const Course& course, const Landmark& landmark);

/// Latest first detection over the true positions of the landmark (the goal must be seen
/// wherever it truly is), metres; kNever if some position is never seen. Exact for an exactly
/// charted landmark; with a position error e, the maximum over the charted position shifted to
/// `error_samples` points of the circle of radius e, of the circle of radius e/2, and 0.
double certain_detection(const Sonar& sonar, const Course& course, const Landmark& landmark,
                         int error_samples);

/// True if V(x, θ) meets the landmark wherever it truly is (sampled error disk as above).
bool certainly_seen(const Sonar& sonar, const Vec2& x, double theta_rad, const Landmark& landmark,
                    int error_samples);

/// Simulation settings.
struct SimOptions {
  /// The largest current, m/s: every trajectory meets a current of exactly this magnitude (the
  /// bound, the worst case), its direction spread over the circle — the extreme drifts first.
  double current_mps = 0;
  int samples = 2000;      ///< trajectories per leg
  std::uint64_t seed = 1;  ///< the random points and δ of leg i come from (seed, i)
  int error_samples = 64;  ///< true positions sampled on an uncertain landmark's error circle
  bool keep_all = false;   ///< keep every trajectory in LegReport::all (for the layers)
};

/// The water a trajectory moves through, constant during a leg (DESIGN.md §2.7): the speed
/// through the water and the current. The ground velocity is speed·u(heading) + current; the
/// sonar looks along the heading.
struct Water {
  double speed_mps = 1;
  Vec2 current_mps{0, 0};
};

/// The course over the ground (internal radians) and the ground speed (m/s) of a vehicle
/// heading along `heading_rad` in `water`.
std::array<double, 2> course_in(const Water& water, double heading_rad);

/// Why a trajectory fails.
enum class Outcome {
  Ok,
  ForbiddenFirst,
  Tie,
  GoalMissed,
  BeyondMaxLength,
  Obstacle,
  DepartureNotSeen,
  Timeout,  ///< a dive: the leg's longest duration passed before any detection
  /// A dive: a detection before the goal's earliest time (duration_s[0]): certainly not the
  /// goal, so the vehicle aborts (issue #28).
  RejectedDetection,
};

/// One simulated trajectory.
struct Trajectory {
  Vec2 departure;               ///< departure point, local metres
  double delta_deg = 0;         ///< heading error δ, degrees (positive: counter-clockwise)
  double heading_rad = 0;       ///< true heading θd + δ, internal radians: the sonar's axis
  double course_rad = 0;        ///< the course over the ground (the heading, in still water)
  double detection_m = kNever;  ///< distance travelled until the goal is certainly detected
  double end_m = 0;             ///< where the trajectory stops: detection, or the failure
  Water water;                  ///< the speed through the water and the current met
  Outcome outcome = Outcome::Ok;
  std::string detail;  ///< what went wrong (empty when Ok)
  bool ok() const { return outcome == Outcome::Ok; }
};

/// The simulation of one leg.
struct LegReport {
  int leg = 0;
  int from = -1;
  int to = 0;
  double heading_deg = 0;
  long trajectories = 0;
  long failures = 0;
  double min_detection_m = kNever;  ///< over the good trajectories
  double max_detection_m = 0;
  long outside_plan_bounds = 0;        ///< good trajectories detecting outside the plan's distance_m
  std::vector<Vec2> departure_points;  ///< the structured points and some random ones (figures)
  std::vector<Trajectory> kept;        ///< fans of δ from a few points (figures) and failures
  std::vector<Trajectory> all;         ///< every trajectory, with SimOptions::keep_all
  std::optional<Trajectory> first_failure;
};

/// The simulation of a whole plan.
struct SimReport {
  std::uint64_t seed = 0;
  int samples = 0;
  std::vector<LegReport> legs;
  /// Failures over all legs.
  long failures() const;
};

/// Simulates one trajectory of leg `leg` from `departure` with heading error `delta_deg`, in
/// `water` (still by default).
Trajectory simulate_trajectory(const Map& map, const io::plan::PlanFile& plan, int leg, const Vec2& departure,
                               double delta_deg, int error_samples = 64, const Water& water = {});

/// The departure points of a leg before random ones: the start point, or the vertices of the
/// departure set (outer rings and holes) and then points at 1/4, 1/2 and 3/4 of every edge, at
/// most `limit` of them (vertices first; each kind evenly spread when there are too many).
std::vector<Vec2> structured_points(const io::plan::PlanLeg& leg, int limit);

/// Simulates `options.samples` trajectories per leg (see the file comment). Throws
/// revisit::Error if options are out of range or a departure set is empty.
SimReport simulate(const Map& map, const io::plan::PlanFile& plan, const SimOptions& options);

/// A name for an outcome ("ok", "forbidden landmark first", …).
std::string outcome_name(Outcome outcome);

}  // namespace revisit::sim
