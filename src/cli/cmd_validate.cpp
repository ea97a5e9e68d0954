// revisit validate: checks a map and prints what it contains, or every problem it has.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>

#include "commands.h"
#include "common.h"
#include "revisit/core/error.h"
#include "revisit/core/plain_geometry.h"
#include "revisit/io/geodesy/geo.h"
#include "revisit/io/map/map_reader.h"

namespace revisit::cli {
namespace {

struct ValidateOptions {
  std::string map;
};

/// Bounding box (xmin, ymin, xmax, ymax) that grows with points.
struct Extent {
  double xmin = HUGE_VAL, ymin = HUGE_VAL, xmax = -HUGE_VAL, ymax = -HUGE_VAL;
  void add(const Vec2& p, double r = 0) {
    xmin = std::min(xmin, p.x - r);
    ymin = std::min(ymin, p.y - r);
    xmax = std::max(xmax, p.x + r);
    ymax = std::max(ymax, p.y + r);
  }
  void add(const std::vector<Vec2>& points) {
    for (const Vec2& p : points) add(p);
  }
};

std::string lonlat_text(const io::geodesy::LonLat& g) {
  return "[" + fixed(g.lon_deg, 7) + ", " + fixed(g.lat_deg, 7) + "]";
}

/// A 2-d tree over points (indices into `p`), for the nearest-neighbour statistic: building
/// and all n queries are O(n log n) (the O(n²) double loop took 7 s at 40,000 landmarks).
class KdTree {
 public:
  explicit KdTree(const std::vector<Vec2>& p) : p_(p), index_(p.size()) {
    for (std::size_t i = 0; i < index_.size(); ++i) index_[i] = i;
    build(0, index_.size(), 0);
  }

  /// Distance from p[i] to the nearest other point (another index; it may coincide).
  double nearest_other(std::size_t i) const {
    double best2 = std::numeric_limits<double>::infinity();
    search(0, index_.size(), 0, i, best2);
    return std::sqrt(best2);
  }

 private:
  void build(std::size_t lo, std::size_t hi, int depth) {
    if (hi - lo <= 1) return;
    const std::size_t mid = lo + (hi - lo) / 2;
    std::nth_element(index_.begin() + static_cast<std::ptrdiff_t>(lo),
                     index_.begin() + static_cast<std::ptrdiff_t>(mid),
                     index_.begin() + static_cast<std::ptrdiff_t>(hi),
                     [&](std::size_t a, std::size_t b) { return coord(a, depth) < coord(b, depth); });
    build(lo, mid, depth + 1);
    build(mid + 1, hi, depth + 1);
  }
  double coord(std::size_t i, int depth) const { return depth % 2 == 0 ? p_[i].x : p_[i].y; }

  void search(std::size_t lo, std::size_t hi, int depth, std::size_t query, double& best2) const {
    if (lo >= hi) return;
    const std::size_t mid = lo + (hi - lo) / 2;
    const std::size_t k = index_[mid];
    if (k != query) {
      const double dx = p_[k].x - p_[query].x, dy = p_[k].y - p_[query].y;
      best2 = std::min(best2, dx * dx + dy * dy);
    }
    const double d = coord(query, depth) - coord(k, depth);
    // The near side first; the far side only if the splitting line is closer than the best.
    if (d < 0) {
      search(lo, mid, depth + 1, query, best2);
      if (d * d < best2) search(mid + 1, hi, depth + 1, query, best2);
    } else {
      search(mid + 1, hi, depth + 1, query, best2);
      if (d * d < best2) search(lo, mid, depth + 1, query, best2);
    }
  }

  const std::vector<Vec2>& p_;
  std::vector<std::size_t> index_;
};

std::vector<double> nearest_neighbour_distances(const std::vector<Vec2>& centres) {
  const KdTree tree(centres);
  std::vector<double> nearest(centres.size());
  for (std::size_t i = 0; i < centres.size(); ++i) nearest[i] = tree.nearest_other(i);
  return nearest;
}

Extent extent_of(const Map& map) {
  Extent extent;
  for (const Landmark& l : map.landmarks) extent.add(l.shape);
  for (const Landmark& t : map.targets) extent.add(t.shape);
  for (const Obstacle& ob : map.obstacles) extent.add(ob.polygon);
  if (map.start.is_point())
    extent.add(map.start.shape.front(), map.start.radius_m);
  else
    extent.add(map.start.shape);
  return extent;
}

/// The landmarks, targets, start, obstacles, extent and origin of the map read from `path`.
void print_features(const std::string& path, const Map& map) {
  std::size_t points = 0, polygons = 0, uncertain = 0;
  for (const Landmark& l : map.landmarks) {
    (l.is_point() ? points : polygons) += 1;
    if (l.position_error_m > 0) ++uncertain;
  }
  const Extent extent = extent_of(map);
  std::cout << path << ": valid map \"" << map.name << "\"\n"
            << "  landmarks: " << map.landmarks.size() << " (" << points << " points, " << polygons
            << " polygons; " << uncertain << " with a position error)\n";
  for (std::size_t t = 0; t < map.targets.size(); ++t)
    std::cout << (map.is_tour() ? "  target " + std::to_string(t + 1) + ": " : "  target:    ")
              << map.targets[t].id << " ("
              << (map.targets[t].is_point() ? "point"
                                            : std::to_string(map.targets[t].shape.size()) + "-vertex polygon")
              << ")\n";
  if (map.start.is_point())
    std::cout << "  start:     point [" << fixed(map.start.shape[0].x, 2) << ", "
              << fixed(map.start.shape[0].y, 2) << "] m, radius " << fixed(map.start.radius_m, 2) << " m\n";
  else
    std::cout << "  start:     " << map.start.shape.size() << "-vertex polygon\n";
  std::cout << "  obstacles: " << map.obstacles.size() << "\n"
            << "  extent:    x [" << fixed(extent.xmin, 1) << ", " << fixed(extent.xmax, 1) << "] m, y ["
            << fixed(extent.ymin, 1) << ", " << fixed(extent.ymax, 1) << "] m ("
            << fixed(extent.xmax - extent.xmin, 1) << " m x " << fixed(extent.ymax - extent.ymin, 1)
            << " m)\n";
  if (map.origin) {
    const io::geodesy::LocalFrame frame(*map.origin);
    std::cout << "  origin:    lat " << fixed(map.origin->lat_deg, 7) << ", lon "
              << fixed(map.origin->lon_deg, 7) << " (WGS-84); extent from "
              << lonlat_text(frame.to_wgs84({extent.xmin, extent.ymin})) << " to "
              << lonlat_text(frame.to_wgs84({extent.xmax, extent.ymax})) << " [lon, lat]\n";
  } else {
    std::cout << "  origin:    none (layers are written in local metres only)\n";
  }
}

void print_sensor_and_motion(const Map& map) {
  std::cout << "  sensor:    range " << map.sensor.range_min_m << " to " << map.sensor.range_max_m
            << " m, half aperture " << map.sensor.half_aperture_deg << " deg (beam "
            << 2 * map.sensor.half_aperture_deg << " deg)\n"
            << "  motion:    heading error +/- " << map.motion.heading_error_deg << " deg, speed "
            << map.motion.speed_mps << " m/s +/- " << 100 * map.motion.speed_error << " %, legs "
            << (map.motion.max_leg_length_m ? "up to " + fixed(*map.motion.max_leg_length_m, 1) + " m"
                                            : std::string("unbounded"))
            << "\n"
            << "  current:   "
            << (map.motion.current_mps > 0
                    ? "up to " + shortest(map.motion.current_mps) + " m/s, any direction: courses up to " +
                          fixed(map.motion.drift_deg(), 2) + " deg off the heading, ground speed " +
                          shortest(map.motion.slowest_ground_speed_mps()) + " to " +
                          shortest(map.motion.fastest_ground_speed_mps()) + " m/s"
                    : std::string("none (still water)"))
            << "\n";
}

// Spacing of the relocation chain (landmarks and the target): a leg can only be certified
// between features whose registration maps are close, so this is the first thing to know.
void print_spacing(const Map& map) {
  std::vector<Vec2> centres;
  for (const Landmark& l : map.landmarks) centres.push_back(centroid(l.shape));
  for (const Landmark& t : map.targets) centres.push_back(centroid(t.shape));
  if (centres.size() >= 2) {
    std::vector<double> nearest = nearest_neighbour_distances(centres);
    std::sort(nearest.begin(), nearest.end());
    const double median = nearest.size() % 2
                              ? nearest[nearest.size() / 2]
                              : (nearest[nearest.size() / 2 - 1] + nearest[nearest.size() / 2]) / 2;
    const auto isolated =
        std::count_if(nearest.begin(), nearest.end(), [&](double d) { return d > map.sensor.range_max_m; });
    std::cout << "  spacing:   nearest-neighbour distance between landmarks and target (centres) min "
              << fixed(nearest.front(), 1) << " m, median " << fixed(median, 1) << " m, max "
              << fixed(nearest.back(), 1) << " m; " << isolated << " of " << nearest.size()
              << " have no other within range_max_m (" << map.sensor.range_max_m << " m)\n";
  }
}

int run_validate(const ValidateOptions& o) {
  const io::map::MapDiagnosis diagnosis = io::map::diagnose_map(o.map);
  if (!diagnosis.map) {
    for (const std::string& problem : diagnosis.problems) std::cerr << "revisit: error: " << problem << "\n";
    std::cerr << "revisit: " << o.map << ": not a valid map (" << diagnosis.problems.size()
              << (diagnosis.problems.size() == 1 ? " problem" : " problems") << ")\n";
    return 2;
  }
  const Map& map = *diagnosis.map;
  print_features(o.map, map);
  print_sensor_and_motion(map);
  print_spacing(map);
  return 0;
}

}  // namespace

void add_validate(CLI::App& app, Runner& run) {
  auto o = std::make_shared<ValidateOptions>();
  CLI::App* sub = app.add_subcommand(
      "validate", "Check a map: print what it contains, or every problem it has (exit 0 valid, 2 invalid)");
  sub->add_option("map", o->map, "map file (JSON, DESIGN.md section 6)")->required();
  sub->callback([&run, o] { run = [o] { return run_validate(*o); }; });
}

}  // namespace revisit::cli
