#include "revisit/sim/simulate.h"
#include "revisit/core/box.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "random.h"
#include "revisit/core/error.h"
#include "revisit/core/plain_geometry.h"
#include "revisit/core/units.h"

namespace revisit::sim {
namespace {

using detail::Random;

constexpr int kFanPoints = 3;  ///< random points whose trajectories are kept for figures
constexpr int kFanSize = 7;    ///< δ values per fan, both extremes included
constexpr int kMaxKeptFailures = 20;

std::string metres(double v) {
  if (!std::isfinite(v)) return "never";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4f m", v);
  return buf;
}

/// The true positions of a landmark tried for the goal's and the departure's "wherever it is".
std::vector<Vec2> error_shifts(double e, int samples) {
  std::vector<Vec2> shifts{{0, 0}};
  if (e <= 0) return shifts;
  const int n = std::max(samples, 8), inner = std::max(n / 4, 4);
  for (int k = 0; k < n; ++k)
    shifts.push_back({e * std::cos(2 * kPi * k / n), e * std::sin(2 * kPi * k / n)});
  for (int k = 0; k < inner; ++k)
    shifts.push_back(
        {0.5 * e * std::cos(2 * kPi * (k + 0.5) / inner), 0.5 * e * std::sin(2 * kPi * (k + 0.5) / inner)});
  return shifts;
}

std::vector<Vec2> shifted(const std::vector<Vec2>& shape, Vec2 w) {
  std::vector<Vec2> out = shape;
  for (Vec2& v : out) v = {v.x + w.x, v.y + w.y};
  return out;
}

/// Uniform random points of a polygon set (area-weighted choice, rejection in the box).
class InteriorSampler {
 public:
  explicit InteriorSampler(const PlainPolygonSet& set) : set_(set) {
    double total = 0;
    for (const PlainPolygon& p : set) {
      total += std::max(polygon_area(p), 0.0);
      cumulative_.push_back(total);
      Box b = Box::empty();
      for (const Vec2& v : p.outer) b.extend(v.x, v.y);
      boxes_.push_back(b);
    }
  }
  std::optional<Vec2> draw(Random& rng) const {
    if (cumulative_.empty() || !(cumulative_.back() > 0)) return std::nullopt;
    const double pick = rng.uniform() * cumulative_.back();
    const std::size_t i = std::min<std::size_t>(
        std::upper_bound(cumulative_.begin(), cumulative_.end(), pick) - cumulative_.begin(),
        set_.size() - 1);
    const auto& b = boxes_[i];
    for (int tries = 0; tries < 100000; ++tries) {
      const Vec2 z{rng.uniform(b.xmin, b.xmax), rng.uniform(b.ymin, b.ymax)};
      if (in_polygon(set_[i], z)) return z;
    }
    return std::nullopt;
  }

 private:
  const PlainPolygonSet& set_;
  std::vector<double> cumulative_;
  std::vector<Box> boxes_;
};

}  // namespace

double earliest_detection(const Sonar& sonar, const Course& course, const Landmark& l) {
  return first_detection(sonar, course, l.shape, l.position_error_m);
}

double certain_detection(const Sonar& sonar, const Course& course, const Landmark& l, int error_samples) {
  double worst = 0;
  for (const Vec2& w : error_shifts(l.position_error_m, error_samples)) {
    worst = std::max(worst, first_detection(sonar, course, shifted(l.shape, w), 0));
    if (!std::isfinite(worst)) break;
  }
  return worst;
}

bool certainly_seen(const Sonar& sonar, const Vec2& x, double theta_rad, const Landmark& l,
                    int error_samples) {
  for (const Vec2& w : error_shifts(l.position_error_m, error_samples))
    if (!sees_region(sonar, x, theta_rad, shifted(l.shape, w), 0)) return false;
  return true;
}

long SimReport::failures() const {
  long n = 0;
  for (const LegReport& l : legs) n += l.failures;
  return n;
}

std::string outcome_name(Outcome o) {
  switch (o) {
    case Outcome::Ok:
      return "ok";
    case Outcome::ForbiddenFirst:
      return "another landmark detected first";
    case Outcome::Tie:
      return "tie with another landmark";
    case Outcome::GoalMissed:
      return "goal never detected";
    case Outcome::BeyondMaxLength:
      return "goal detected beyond max_leg_length_m";
    case Outcome::Obstacle:
      return "obstacle entered before the detection";
    case Outcome::DepartureNotSeen:
      return "departure landmark not seen at departure";
    case Outcome::Timeout:
      return "the leg's longest duration passed before the goal was detected";
    case Outcome::RejectedDetection:
      return "a detection before the goal's earliest time: not the goal, the vehicle aborts";
  }
  return "?";
}

std::array<double, 2> course_in(const Water& water, double heading_rad) {
  const Vec2 g{water.speed_mps * std::cos(heading_rad) + water.current_mps.x,
               water.speed_mps * std::sin(heading_rad) + water.current_mps.y};
  if (water.current_mps.x == 0 && water.current_mps.y == 0) return {heading_rad, water.speed_mps};
  return {std::atan2(g.y, g.x), std::hypot(g.x, g.y)};
}

Trajectory simulate_trajectory(const Map& map, const io::plan::PlanFile& plan, int leg_index, const Vec2& x,
                               double delta_deg, int error_samples, const Water& water) {
  const io::plan::PlanLeg& leg = plan.legs.at(static_cast<std::size_t>(leg_index));
  const Sonar sonar = sonar_of(map.sensor);
  Trajectory tr;
  tr.departure = x;
  tr.delta_deg = delta_deg;
  tr.water = water;
  // Internal angle θd = 90° − heading; the true heading adds δ (constant along the leg), and
  // the current turns the course away from it. The sonar looks along the heading.
  tr.heading_rad = radians(internal_angle_deg_approx(leg.heading_deg) + delta_deg);
  tr.course_rad = course_in(water, tr.heading_rad)[0];
  const Course course{x, tr.course_rad, std::remainder(tr.heading_rad - tr.course_rad, 2 * kPi)};
  const Landmark& goal = io::plan::landmark_at(map, leg.to);

  if (leg.from >= 0) {
    const Landmark& dep = io::plan::landmark_at(map, leg.from);
    const bool seen = plan.method == 1
                          ? certainly_seen(sonar, x, tr.heading_rad, dep, error_samples)
                          : certainly_seen(ring_of(sonar), x, tr.heading_rad, dep, error_samples);
    if (!seen) {
      tr.outcome = Outcome::DepartureNotSeen;
      tr.detail = "the departure landmark " + dep.id +
                  (plan.method == 1 ? " is not in the sonar sector at departure (method 1)"
                                    : " is not within range at departure (method 2)");
      tr.end_m = 0;
      return tr;
    }
  }

  const double t_goal = certain_detection(sonar, course, goal, error_samples);
  tr.detection_m = t_goal;
  // The earliest thing that goes wrong, if anything does.
  double fail_at = kNever;
  auto fail = [&](double t, Outcome o, std::string detail) {
    if (tr.outcome == Outcome::Ok || t < fail_at) {
      fail_at = t;
      tr.outcome = o;
      tr.detail = std::move(detail);
    }
  };
  for (int i = 0; i < io::plan::landmark_count(map); ++i) {
    if (i == leg.from || i == leg.to) continue;
    const Landmark& l = io::plan::landmark_at(map, i);
    const double t = earliest_detection(sonar, course, l);
    if (!std::isfinite(t) || !(t <= t_goal + kTieTolerance_m)) continue;
    const bool tie = std::abs(t - t_goal) <= kTieTolerance_m;
    fail(t, tie ? Outcome::Tie : Outcome::ForbiddenFirst,
         (tie ? "tie: " + l.id + " and the goal " + goal.id + " both detected at " + metres(t)
              : l.id + " detected first, at " + metres(t) + " (the goal " + goal.id + " at " +
                    metres(t_goal) + ")"));
  }
  for (const Obstacle& o : map.obstacles) {
    const double t = first_entry(course, o.polygon);
    if (std::isfinite(t) && t <= t_goal + kTieTolerance_m)
      fail(t, Outcome::Obstacle,
           "enters obstacle " + o.id + " at " + metres(t) + " (the goal " + goal.id + " at " +
               metres(t_goal) + ")");
  }
  if (!std::isfinite(t_goal)) {
    fail(kNever, Outcome::GoalMissed, "the goal " + goal.id + " is never detected (wherever it truly is)");
  } else if (map.motion.max_leg_length_m && t_goal > *map.motion.max_leg_length_m) {
    fail(*map.motion.max_leg_length_m, Outcome::BeyondMaxLength,
         "the goal " + goal.id + " is detected at " + metres(t_goal) + ", beyond max_leg_length_m " +
             metres(*map.motion.max_leg_length_m));
  }
  if (tr.ok()) {
    tr.end_m = t_goal;
  } else {
    // Where to stop drawing a failed trajectory: at the failure, or a sonar range further.
    tr.end_m = std::isfinite(fail_at) ? fail_at
                                      : (map.motion.max_leg_length_m ? *map.motion.max_leg_length_m
                                                                     : 4 * map.sensor.range_max_m);
  }
  return tr;
}

std::vector<Vec2> structured_points(const io::plan::PlanLeg& leg, int limit) {
  if (leg.start_point) return {*leg.start_point};
  if (limit <= 0) return {};
  // The vertices first (a guarantee that only holds on a closed boundary fails there first),
  // then points along every edge at a quarter, half and three quarters of its length.
  std::vector<Vec2> vertices, along;
  auto ring = [&](const std::vector<Vec2>& r) {
    for (std::size_t i = 0; i < r.size(); ++i) {
      const Vec2 a = r[i], b = r[(i + 1) % r.size()];
      vertices.push_back(a);
      for (double t : {0.5, 0.25, 0.75}) along.push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
    }
  };
  for (const PlainPolygon& p : leg.departure) {
    ring(p.outer);
    for (const auto& h : p.holes) ring(h);
  }
  auto spread = [](const std::vector<Vec2>& all, std::size_t n, std::vector<Vec2>& out) {
    if (all.size() <= n) {
      out.insert(out.end(), all.begin(), all.end());
      return;
    }
    for (std::size_t k = 0; k < n; ++k) out.push_back(all[k * all.size() / n]);
  };
  std::vector<Vec2> points;
  const auto n = static_cast<std::size_t>(limit);
  spread(vertices, n, points);
  spread(along, n - points.size(), points);
  return points;
}

SimReport simulate(const Map& map, const io::plan::PlanFile& plan, const SimOptions& o) {
  if (o.samples < 1) throw Error(Parameter{"samples"}, "must be at least 1 trajectory per leg");
  if (o.error_samples < 8) throw Error("error_samples: must be at least 8 positions on the error circle");
  Motion water_motion = map.motion;
  water_motion.current_mps = o.current_mps;
  check_current_mps(water_motion);
  SimReport report;
  report.seed = o.seed;
  report.samples = o.samples;
  const double alpha = map.motion.heading_error_deg;
  for (std::size_t li = 0; li < plan.legs.size(); ++li) {
    const io::plan::PlanLeg& leg = plan.legs[li];
    LegReport r;
    r.leg = static_cast<int>(li);
    r.from = leg.from;
    r.to = leg.to;
    r.heading_deg = leg.heading_deg;
    Random rng{o.seed ^ (0xD1B54A32D192ED03ULL * (li + 1))};
    const InteriorSampler sampler(leg.departure);
    auto random_point = [&]() -> Vec2 {
      if (leg.start_point) return *leg.start_point;
      if (auto z = sampler.draw(rng)) return *z;
      throw Error("leg " + std::to_string(li) + " (" + io::plan::node_name(map, leg.from) + " -> " +
                  io::plan::node_name(map, leg.to) +
                  "): no interior point found in its departure set (empty or degenerate)");
    };
    const std::vector<Vec2> structured = structured_points(leg, o.samples / 4);
    r.departure_points = structured;

    // The water of a trajectory: in a current, a current of magnitude c — at `side` ±1 the
    // direction that turns the course farthest from the heading (perpendicular to the ground
    // velocity, at 90° + β from the heading, at the slowest speed), else a random direction and
    // speed. In still water the speed changes when, never whether: it is not drawn.
    const double c = o.current_mps, v_min = map.motion.slowest_speed_mps(),
                 v_max = map.motion.speed_mps * (1 + map.motion.speed_error);
    const double theta_d = radians(internal_angle_deg_approx(leg.heading_deg));
    auto water = [&](double delta, int side) {
      Water w{map.motion.speed_mps, {0, 0}};
      if (c <= 0) return w;
      double direction = 0;
      if (side != 0) {
        w.speed_mps = v_min;
        direction = theta_d + radians(delta) + side * (kPi / 2 + std::asin(c / v_min));
      } else {
        w.speed_mps = rng.uniform(v_min, v_max);
        direction = rng.uniform(-kPi, kPi);
      }
      w.current_mps = {c * std::cos(direction), c * std::sin(direction)};
      return w;
    };
    auto record = [&](const Vec2& x, double delta, bool keep, const Water& w) {
      Trajectory t = simulate_trajectory(map, plan, r.leg, x, delta, o.error_samples, w);
      ++r.trajectories;
      if (o.keep_all) r.all.push_back(t);
      if (t.ok()) {
        r.min_detection_m = std::min(r.min_detection_m, t.detection_m);
        r.max_detection_m = std::max(r.max_detection_m, t.detection_m);
        // The bounds hold from the leg's start region: with a relocation error, the departure
        // point's clearance disk (planning::detail::leg_start_region), not the whole set drawn here.
        const bool bounds = leg.distance_m[1] > 0 &&
                            (!leg.relocation || plan.parameters.relocation_error_m <= 0 ||
                             std::hypot(x.x - leg.relocation->point.x, x.y - leg.relocation->point.y) <=
                                 leg.relocation->clearance_m);
        if (bounds && (t.detection_m < leg.distance_m[0] - 1e-6 || t.detection_m > leg.distance_m[1] + 1e-6))
          ++r.outside_plan_bounds;
        if (keep) r.kept.push_back(t);
      } else {
        ++r.failures;
        if (!r.first_failure) r.first_failure = t;
        if (r.failures <= kMaxKeptFailures) r.kept.push_back(t);
      }
    };
    long k = 0;
    // Every vertex and edge midpoint with both extreme heading errors.
    for (const Vec2& x : structured)
      for (double delta : {-alpha, alpha})
        if (k++ < o.samples) record(x, delta, false, water(delta, delta < 0 ? -1 : 1));
    // Then random points: the first few with a fan of δ (kept for the figure), the others with
    // −α, +α and a random δ.
    int group = 0;
    while (k < o.samples) {
      const Vec2 x = random_point();
      if (r.departure_points.size() < structured.size() + 200) r.departure_points.push_back(x);
      if (group < kFanPoints) {
        for (int f = 0; f < kFanSize && k < o.samples; ++f, ++k)
          record(x, -alpha + 2 * alpha * f / (kFanSize - 1), true, water(0, 0));
      } else {
        const double deltas[3] = {-alpha, alpha, rng.uniform(-alpha, alpha)};
        for (int f = 0; f < 3 && k < o.samples; ++f, ++k) record(x, deltas[f], false, water(deltas[f], 0));
      }
      ++group;
    }
    report.legs.push_back(std::move(r));
  }
  return report;
}

}  // namespace revisit::sim
