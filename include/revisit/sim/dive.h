// revisit::sim whole dives (DESIGN.md §11, paper §IV and Fig. 9): a plan flown from the map's
// start to its (last) target, leg after leg, as a vehicle flies it. Per dive, one constant
// compass bias δ ∈ [−α, α], one speed factor in [1 − e, 1 + e] and the true position of every
// landmark in its error disk are drawn. Each leg runs until the sonar (the raw model of
// sim/detection.h, with the landmarks at their true positions) first detects any landmark or
// enters an obstacle; landmarks are indistinguishable, so the dive fails when that first
// detection is not the leg's goal, or when the leg's longest duration (plan.json duration_s)
// passes first. After a detection the vehicle relocates on the sonar fix: it reaches the next
// leg's departure point as measured from the landmark where it truly is (so off by the
// landmark's offset from its chart position), within the plan's relocation error (a point drawn
// uniformly in that disk, its boundary included), and leaves there at the next heading with the
// same bias. `switch_at_detection` flies the naive rule instead: the next leg starts where the
// goal was detected, with no relocation. A certified plan fails no dive. No CGAL.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "revisit/core/map.h"
#include "revisit/io/plan/plan_file.h"
#include "revisit/sim/simulate.h"

namespace revisit::sim {

/// How to fly the dives.
struct DiveOptions {
  /// The largest current, m/s: each leg of a dive meets a current of this magnitude (the bound)
  /// in a direction of its own, constant during the leg.
  double current_mps = 0;
  long dives = 1000;
  std::uint64_t seed = 1;  ///< dive i draws from (seed, i) alone: any dive can be flown again by itself
  long first_dive = 0;     ///< fly dives first_dive … first_dive + dives − 1
  bool switch_at_detection = false;  ///< the naive rule: turn at the first detection, no relocation
  int kept_dives = 20;               ///< dives whose tracks are kept for the layers (and every failure's)
  /// Issue #28: each leg's goal is missed with this probability, independently (its pass through
  /// the goal's detection area goes unseen); the leg then runs on until the timeout or another
  /// detection. 0: no miss, and nothing more is drawn (the dives of 0 are the dives as before).
  double miss_rate = 0;
  /// A test's forced miss: the goal of this leg (0-based) is missed in every dive (−1: none).
  int missed_leg = -1;
};

/// How a dive ends (issue #28).
enum class DiveEnd {
  Reached,           ///< every leg detected its goal: the target is reached
  Recovered,         ///< a leg timed out, and its recovery (plan --recovery) reached the target, or
                     ///< the landmark where the plan resumes and then the plan the target
  CertifiedAbort,    ///< a timeout, or a detection outside the goal's window (certainly not the goal)
  WrongAssociation,  ///< another landmark detected inside the window and taken for the goal
  OtherFailure,      ///< an obstacle entered, the departure landmark not seen, …
};

/// One leg as flown in a dive.
struct FlownLeg {
  Vec2 departure;               ///< where the leg started (after the relocation)
  double heading_rad = 0;       ///< heading θd + δ, internal radians: the sonar's axis
  double course_rad = 0;        ///< the course over the ground (the heading, in still water)
  Vec2 current_mps{0, 0};       ///< the current met on this leg
  double end_m = 0;             ///< metres flown until the leg ended (detection or failure)
  double ground_speed_mps = 0;  ///< the speed over the ground on this leg
  bool goal_missed = false;     ///< the goal went unseen on this leg (DiveOptions::miss_rate)
  Outcome outcome = Outcome::Ok;
  std::string detail;  ///< what went wrong (empty when Ok)
};

/// One dive.
struct Dive {
  long index = 0;
  double bias_deg = 0;      ///< the compass bias δ of the whole dive, degrees (counter-clockwise positive)
  double speed_factor = 1;  ///< the speed of the whole dive over the commanded one
  std::vector<FlownLeg> legs;  ///< the legs flown, the last one the failure if the dive failed
  /// After a timeout on leg `recovered_from` (−1: none), the recovery's legs flown from there.
  std::vector<FlownLeg> recovery;
  int recovered_from = -1;
  /// After a recovery that resumes the plan at leg `resumed_from` (0-based; −1: none), the
  /// plan's legs flown from there, the first after its relocation.
  std::vector<FlownLeg> resumed;
  int resumed_from = -1;
  bool ok() const { return !legs.empty() && legs.back().outcome == Outcome::Ok; }
  /// The leg that failed (−1: none).
  int failed_leg() const { return ok() ? -1 : static_cast<int>(legs.size()) - 1; }
  DiveEnd end() const;
};

/// The dives of a plan.
struct DiveReport {
  std::uint64_t seed = 0;
  long first_dive = 0;
  long dives = 0;
  long failed = 0;
  std::vector<long> failures_per_leg;  ///< dives that failed on each leg of the plan
  std::optional<Dive> first_failure;
  std::vector<Dive> kept;      ///< the first kept_dives dives, then the failures (at most kept_dives more)
  long misses = 0;             ///< legs whose goal was missed
  std::array<long, 5> ends{};  ///< dives per DiveEnd
  long ended(DiveEnd e) const { return ends[static_cast<std::size_t>(e)]; }
};

/// Where a vehicle that left `x` on `leg` with heading `heading_rad` (internal radians) in
/// `water` is when the leg's timeout passes with nothing detected: duration_s[1] at its ground
/// speed along its course, or max_leg_length_m if that comes first.
Vec2 timeout_position(const Map& map, const io::plan::PlanLeg& leg, const Vec2& x, double heading_rad,
                      const Water& water);

/// Flies dive `index` of `seed` (DiveOptions: switch_at_detection).
Dive fly_dive(const Map& map, const io::plan::PlanFile& plan, std::uint64_t seed, long index,
              bool switch_at_detection, double current_mps = 0, double miss_rate = 0, int missed_leg = -1);

/// Flies the dives of `options`. Throws revisit::Error for a plan with no plan in it, a leg
/// after the first without a departure point (relocation) when relocating, or out-of-range
/// options.
DiveReport simulate_dives(const Map& map, const io::plan::PlanFile& plan, const DiveOptions& options);

}  // namespace revisit::sim
