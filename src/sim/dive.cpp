#include "revisit/sim/dive.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "random.h"
#include "revisit/core/box.h"
#include "revisit/core/error.h"
#include "revisit/core/plain_geometry.h"
#include "revisit/core/units.h"

namespace revisit::sim {
namespace {

using detail::Random;

std::string metres(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4f m", v);
  return buf;
}

/// The world of one dive: every landmark where it truly is.
struct TrueMap {
  std::vector<std::vector<Vec2>> shapes;  ///< by plan index (landmarks, then targets)
  std::vector<Vec2> offsets;              ///< true position less the charted one
};

TrueMap draw_true_map(const Map& map, Random& rng) {
  TrueMap w;
  for (int i = 0; i < io::plan::landmark_count(map); ++i) {
    const Landmark& l = io::plan::landmark_at(map, i);
    const Vec2 d = rng.in_disk(l.position_error_m);
    std::vector<Vec2> shape = l.shape;
    for (Vec2& v : shape) v = {v.x + d.x, v.y + d.y};
    w.shapes.push_back(std::move(shape));
    w.offsets.push_back(d);
  }
  return w;
}

/// A point of the map's start set: the point, in its uncertainty disk, or in its polygon.
Vec2 draw_start(const Start& start, Random& rng) {
  if (start.is_point()) {
    const Vec2 d = rng.in_disk(start.radius_m);
    return {start.shape.front().x + d.x, start.shape.front().y + d.y};
  }
  Box b = Box::empty();
  for (const Vec2& v : start.shape) b.extend(v.x, v.y);
  const PlainPolygon polygon{start.shape, {}};
  for (int tries = 0; tries < 100000; ++tries) {
    const Vec2 z{rng.uniform(b.xmin, b.xmax), rng.uniform(b.ymin, b.ymax)};
    if (in_polygon(polygon, z)) return z;
  }
  return centroid(start.shape);
}

/// Flies one leg from x on course θ until the first detection of anything (or the timeout).
FlownLeg fly_leg(const Map& map, const io::plan::PlanFile& plan, const io::plan::PlanLeg& leg,
                 const TrueMap& world, const Vec2& x, double theta, const Water& water, bool relocated,
                 bool goal_missed) {
  const Sonar sonar = sonar_of(map.sensor);
  FlownLeg out;
  out.departure = x;
  out.heading_rad = theta;
  const auto [course_rad, ground_speed_mps] = course_in(water, theta);
  out.course_rad = course_rad;
  out.ground_speed_mps = ground_speed_mps;
  out.goal_missed = goal_missed;
  out.current_mps = water.current_mps;
  auto fail = [&](double at, Outcome o, std::string detail) {
    out.end_m = at;
    out.outcome = o;
    out.detail = std::move(detail);
    return out;
  };
  if (leg.from >= 0 && relocated) {
    // The vehicle left while seeing the departure landmark (method 1), or within its range
    // ring (method 2): it is the one landmark allowed in view, and it is not a new detection.
    const Sonar at_departure = plan.method == 1 ? sonar : ring_of(sonar);
    if (!sees_region(at_departure, x, theta, world.shapes[leg.from]))
      return fail(0, Outcome::DepartureNotSeen,
                  "the departure landmark " + io::plan::landmark_at(map, leg.from).id + " is not " +
                      (plan.method == 1 ? "in the sonar sector" : "within range") + " at departure");
  }
  const Course course{x, course_rad, std::remainder(theta - course_rad, 2 * kPi)};
  const std::string goal = io::plan::landmark_at(map, leg.to).id;
  // A missed goal is never detected on this leg: its pass goes unseen.
  const double t_goal = goal_missed ? kNever : first_detection(sonar, course, world.shapes[leg.to], 0);
  // The first other thing the sonar detects (or the vehicle enters), the departure landmark
  // aside; at the goal's time or before, it is taken for the goal (a tie is ambiguous too).
  double other = kNever;
  std::string other_name;
  bool other_is_obstacle = false;
  for (int i = 0; i < io::plan::landmark_count(map); ++i) {
    if (i == leg.from || i == leg.to) continue;
    const double t = first_detection(sonar, course, world.shapes[i], 0);
    if (t < other) other = t, other_name = io::plan::landmark_at(map, i).id;
  }
  for (const Obstacle& o : map.obstacles) {
    const double t = first_entry(course, o.polygon);
    if (t < other) other = t, other_name = o.id, other_is_obstacle = true;
  }
  const double first = std::min(t_goal, other);
  // The timeout of plan.json, on the clock: metres flown over the ground at this leg's speed.
  const double timeout_m = leg.duration_s[1] > 0 ? leg.duration_s[1] * ground_speed_mps : kNever;
  const double limit_m = std::min(timeout_m, map.motion.max_leg_length_m.value_or(kNever));
  if (!(first <= limit_m)) {
    const bool by_length = map.motion.max_leg_length_m && limit_m == *map.motion.max_leg_length_m;
    return fail(
        std::isfinite(limit_m) ? limit_m : 4 * map.sensor.range_max_m,
        by_length ? Outcome::BeyondMaxLength : Outcome::Timeout,
        (goal_missed ? "the goal " + goal + " was missed; " : std::string()) +
            (std::isfinite(first) ? (t_goal <= other ? "the goal " + goal : other_name) +
                                        " would be detected at " + metres(first) + ", after the " +
                                        (by_length ? "max_leg_length_m " : "timeout at ") + metres(limit_m)
                                  : "nothing is ever detected"));
  }
  if (other <= t_goal + kTieTolerance_m && other_is_obstacle)
    return fail(other, Outcome::Obstacle, "enters obstacle " + other_name + " at " + metres(other));
  // The goal's detection window (issue #28): a detection before duration_s[0] is certainly not
  // the goal (the plan bounds the goal's detection time from below), so the vehicle takes it
  // for no landmark and aborts — it does not relocate on it. One after duration_s[1] cannot
  // happen: the timeout ends the leg first.
  if (leg.duration_s[1] > 0 && first / ground_speed_mps < leg.duration_s[0]) {
    char when[96];
    std::snprintf(when, sizeof when, " at %.3f s, before the goal's earliest time %.3f s",
                  first / ground_speed_mps, leg.duration_s[0]);
    return fail(first, Outcome::RejectedDetection,
                (t_goal <= other ? "the goal " + goal : other_name) + " detected" + when +
                    ": not the goal, the vehicle aborts" + (goal_missed ? " (the goal was missed)" : ""));
  }
  if (other <= t_goal + kTieTolerance_m) {
    return fail(other, std::abs(other - t_goal) <= kTieTolerance_m ? Outcome::Tie : Outcome::ForbiddenFirst,
                other_name + " detected first, at " + metres(other) + ", taken for the goal " + goal +
                    (goal_missed ? " (the goal was missed)" : ""));
  }
  out.end_m = t_goal;
  return out;
}

}  // namespace

DiveEnd Dive::end() const {
  if (ok()) return DiveEnd::Reached;
  const std::vector<FlownLeg>& last = !resumed.empty() ? resumed : !recovery.empty() ? recovery : legs;
  if (&last != &legs && last.back().outcome == Outcome::Ok) return DiveEnd::Recovered;
  switch (last.back().outcome) {
    case Outcome::Timeout:
    case Outcome::RejectedDetection:
    case Outcome::BeyondMaxLength:  // the leg's length flown, nothing detected: known, as a timeout
      return DiveEnd::CertifiedAbort;
    case Outcome::ForbiddenFirst:
    case Outcome::Tie:
      return DiveEnd::WrongAssociation;
    default:
      return DiveEnd::OtherFailure;
  }
}

Vec2 timeout_position(const Map& map, const io::plan::PlanLeg& leg, const Vec2& x, double heading_rad,
                      const Water& water) {
  const auto [course, ground_speed] = course_in(water, heading_rad);
  const double d = std::min(leg.duration_s[1] * ground_speed, map.motion.max_leg_length_m.value_or(kNever));
  return {x.x + d * std::cos(course), x.y + d * std::sin(course)};
}

Dive fly_dive(const Map& map, const io::plan::PlanFile& plan, std::uint64_t seed, long index,
              bool switch_at_detection, double current_mps, double miss_rate, int missed_leg) {
  Random rng{seed ^ (0x9E6C63D0676A9A99ULL * static_cast<std::uint64_t>(index + 1))};
  Dive dive;
  dive.index = index;
  const double alpha = map.motion.heading_error_deg, e = map.motion.speed_error;
  // The extremes first: dive 0 at −α and the slowest speed, dive 1 at +α and the fastest.
  dive.bias_deg = index == 0 ? -alpha : index == 1 ? alpha : rng.uniform(-alpha, alpha);
  dive.speed_factor = index == 0 ? 1 - e : index == 1 ? 1 + e : rng.uniform(1 - e, 1 + e);
  const TrueMap world = draw_true_map(map, rng);
  const double speed = map.motion.speed_mps * dive.speed_factor;
  // Flies `legs` from x (the first from where the vehicle is), leg after leg, into `flown`,
  // until one fails; legs[first] onward, the first flown from x unless `first` > 0, when it
  // starts, as every later one, with its relocation.
  auto fly = [&](const std::vector<io::plan::PlanLeg>& legs, std::size_t first, Vec2 x,
                 std::vector<FlownLeg>& flown_legs, bool main) {
    for (std::size_t k = first; k < legs.size(); ++k) {
      const io::plan::PlanLeg& leg = legs[k];
      if (k > 0 && !switch_at_detection) {
        // The relocation on the sonar fix: the departure point measured from the landmark where
        // it truly is, missed by up to the relocation error.
        const Vec2 miss = rng.in_disk(plan.parameters.relocation_error_m);
        const Vec2 off = world.offsets[leg.from];
        x = {leg.relocation->point.x + off.x + miss.x, leg.relocation->point.y + off.y + miss.y};
      }
      const double theta = radians(internal_angle_deg_approx(leg.heading_deg) + dive.bias_deg);
      // A current of the bound's magnitude, in a direction of the leg's own (none drawn in still
      // water, so that a dive of still water draws what it always drew).
      Water water{speed, {0, 0}};
      if (current_mps > 0) {
        const double direction = rng.uniform(-kPi, kPi);
        water.current_mps = {current_mps * std::cos(direction), current_mps * std::sin(direction)};
      }
      // A miss of the goal (drawn only when misses are asked for, so that other dives draw what
      // they always drew).
      bool missed = main && static_cast<int>(k) == missed_leg;
      if (miss_rate > 0 && rng.uniform() < miss_rate) missed = true;
      flown_legs.push_back(fly_leg(map, plan, leg, world, x, theta, water, !switch_at_detection, missed));
      const FlownLeg& flown = flown_legs.back();
      if (flown.outcome != Outcome::Ok) return;
      x = {x.x + flown.end_m * std::cos(flown.course_rad), x.y + flown.end_m * std::sin(flown.course_rad)};
    }
  };
  fly(plan.legs, 0, draw_start(map.start, rng), dive.legs, true);
  // A timeout with a recovery (plan --recovery): from where the timeout finds the vehicle (in
  // the timeout region, so in the recovery's start polygon), the recovery's legs. A bounded leg
  // flown to its max_leg_length_m is known to have timed out too, and the timeout region holds
  // where it stops (motion::ground_distances).
  const std::size_t last = dive.legs.size() - 1;
  const Outcome ended = dive.legs.back().outcome;
  if (!dive.ok() && (ended == Outcome::Timeout || ended == Outcome::BeyondMaxLength) &&
      !plan.legs[last].recovery.empty()) {
    const FlownLeg& t = dive.legs.back();
    dive.recovered_from = static_cast<int>(last);
    const io::plan::PlanLeg& timed_out = plan.legs[last];
    Vec2 x{t.departure.x + t.end_m * std::cos(t.course_rad),
           t.departure.y + t.end_m * std::sin(t.course_rad)};
    // The turn onto the recovery's first heading ends anywhere within recovery_turn_m (drawn
    // only when there is a turn, so that other dives draw what they always drew).
    if (plan.parameters.recovery_turn_m > 0) {
      const Vec2 turn = rng.in_disk(plan.parameters.recovery_turn_m);
      x = {x.x + turn.x, x.y + turn.y};
    }
    fly(timed_out.recovery, 0, x, dive.recovery, false);
    // A recovery to the departure landmark of a later leg: the plan resumes there.
    if (dive.recovery.back().outcome == Outcome::Ok &&
        timed_out.resumes_at < static_cast<int>(map.landmarks.size())) {
      const std::optional<std::size_t> j = io::plan::resumed_leg(plan.legs, last, map);
      if (!j)  // the plan reader refuses such a plan
        throw InternalError("a recovery resumes at " +
                            map.landmarks[static_cast<std::size_t>(timed_out.resumes_at)].id +
                            ", where no later leg starts");
      dive.resumed_from = static_cast<int>(*j);
      fly(plan.legs, *j, {0, 0}, dive.resumed, false);
    }
  }
  return dive;
}

DiveReport simulate_dives(const Map& map, const io::plan::PlanFile& plan, const DiveOptions& o) {
  if (o.dives < 1 || o.dives > 10000000)
    throw Error(Parameter{"dives"}, "must be from 1 to 10,000,000 dives");
  if (o.first_dive < 0) throw Error(Parameter{"first_dive"}, "must be a dive index >= 0");
  if (!(o.miss_rate >= 0 && o.miss_rate <= 1))
    throw Error(Parameter{"miss_rate"}, "must be a probability in [0, 1]");
  Motion water_motion = map.motion;
  water_motion.current_mps = o.current_mps;
  check_current_mps(water_motion);
  if (!plan.found || plan.legs.empty()) throw Error("the plan file holds no plan: there is no dive to fly");
  if (!o.switch_at_detection)
    for (std::size_t k = 1; k < plan.legs.size(); ++k)
      if (!plan.legs[k].relocation)
        throw Error("legs[" + std::to_string(k) +
                    "]: has no departure_point: the plan was written before departure points existed; plan "
                    "again with this revisit (or fly --switch-at-detection, which needs none)");
  DiveReport r;
  r.seed = o.seed;
  r.first_dive = o.first_dive;
  r.failures_per_leg.assign(plan.legs.size(), 0);
  for (long i = o.first_dive; i < o.first_dive + o.dives; ++i) {
    Dive d = fly_dive(map, plan, o.seed, i, o.switch_at_detection, o.current_mps, o.miss_rate, o.missed_leg);
    ++r.dives;
    ++r.ends[static_cast<std::size_t>(d.end())];
    for (const FlownLeg& l : d.legs) r.misses += l.goal_missed;
    for (const FlownLeg& l : d.recovery) r.misses += l.goal_missed;
    for (const FlownLeg& l : d.resumed) r.misses += l.goal_missed;
    const bool keep = static_cast<long>(r.kept.size()) < o.kept_dives;
    if (!d.ok()) {
      ++r.failed;
      ++r.failures_per_leg[static_cast<std::size_t>(d.failed_leg())];
      if (!r.first_failure) r.first_failure = d;
      if (keep || r.failed <= o.kept_dives) r.kept.push_back(std::move(d));
    } else if (keep) {
      r.kept.push_back(std::move(d));
    }
  }
  return r;
}

}  // namespace revisit::sim
