// revisit::io::geodesy geo — the ONE place where local ENU metres (x East, y North) meet WGS-84
// (DESIGN.md §1), through GeographicLib's LocalCartesian at the map's `origin`, height 0.
// A local point (x, y) is the East and North part of the ENU coordinates of a point ON the
// ellipsoid (sea level); the Up part (the Earth's curvature, about 2 m at 5 km) is dropped.
// So a charted position at sea level has one local (x, y), and back: the conversion is exact
// up to the iteration tolerance (nanometres), not up to the curvature.
#pragma once

#include <memory>

#include "revisit/core/map.h"

namespace GeographicLib {
class LocalCartesian;
}

namespace revisit::io::geodesy {

/// A WGS-84 position in degrees, in GeoJSON order: longitude (East) first, then latitude.
struct LonLat {
  double lon_deg = 0;
  double lat_deg = 0;
};

/// Largest distance from the origin (metres) that the local frame converts: beyond it a
/// tangent plane is no "local" frame any more (the ground is 78 km below it at 1000 km).
constexpr double kMaxGeoDistanceM = 1e6;

/// The local ENU frame of a map with a geodetic origin. Immutable; safe to use from several
/// threads.
class LocalFrame {
 public:
  /// The frame at `origin` (WGS-84 degrees, height 0); throws revisit::Error for a latitude
  /// outside [−90, 90], a longitude outside [−180, 180] or a non-finite value.
  explicit LocalFrame(const GeoOrigin& origin);
  ~LocalFrame();
  LocalFrame(LocalFrame&&) noexcept;
  LocalFrame& operator=(LocalFrame&&) noexcept;
  LocalFrame(const LocalFrame&) = delete;
  LocalFrame& operator=(const LocalFrame&) = delete;

  /// Local ENU metres (x East, y North) of a WGS-84 position at sea level; throws
  /// revisit::Error for a non-finite or out-of-range position or one farther than
  /// kMaxGeoDistanceM from the origin.
  Vec2 to_local(const LonLat& position) const;

  /// WGS-84 position (longitude in [−180, 180]) of a local point (metres, x East, y North);
  /// throws revisit::Error for a non-finite point or one farther than kMaxGeoDistanceM.
  LonLat to_wgs84(const Vec2& local) const;

  /// The origin (WGS-84 degrees).
  const GeoOrigin& origin() const { return origin_; }

 private:
  GeoOrigin origin_;
  std::unique_ptr<const GeographicLib::LocalCartesian> projection_;
};

}  // namespace revisit::io::geodesy
