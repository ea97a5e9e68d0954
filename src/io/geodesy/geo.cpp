#include "revisit/io/geodesy/geo.h"

#include <GeographicLib/LocalCartesian.hpp>

#include <cmath>
#include <cstdio>
#include <string>

#include "revisit/core/error.h"

namespace revisit::io::geodesy {
namespace {

std::string degrees(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

}  // namespace

LocalFrame::LocalFrame(const GeoOrigin& origin) : origin_(origin) {
  if (!(std::isfinite(origin.lat_deg) && origin.lat_deg >= -90 && origin.lat_deg <= 90))
    throw Error("origin.lat: " + degrees(origin.lat_deg) +
                " is not a latitude in [-90, 90] degrees; check that lat and lon are not swapped");
  if (!(std::isfinite(origin.lon_deg) && origin.lon_deg >= -180 && origin.lon_deg <= 180))
    throw Error("origin.lon: " + degrees(origin.lon_deg) +
                " is not a longitude in [-180, 180] degrees; give degrees East");
  projection_ = std::make_unique<const GeographicLib::LocalCartesian>(origin.lat_deg, origin.lon_deg, 0.0);
}

LocalFrame::~LocalFrame() = default;
LocalFrame::LocalFrame(LocalFrame&&) noexcept = default;
LocalFrame& LocalFrame::operator=(LocalFrame&&) noexcept = default;

Vec2 LocalFrame::to_local(const LonLat& p) const {
  if (!(std::isfinite(p.lat_deg) && p.lat_deg >= -90 && p.lat_deg <= 90 && std::isfinite(p.lon_deg) &&
        p.lon_deg >= -180 && p.lon_deg <= 180))
    throw Error("[" + degrees(p.lon_deg) + ", " + degrees(p.lat_deg) +
                "] is not a WGS-84 position [lon, lat] (lon in [-180, 180], lat in [-90, 90]); "
                "give longitude first, then latitude, in degrees");
  double x = 0, y = 0, z = 0;
  projection_->Forward(p.lat_deg, p.lon_deg, 0.0, x, y, z);
  // The straight (chord) distance: a point on the far side of the Earth can have a small
  // (x, y) with a large depth z below the tangent plane.
  if (!(std::hypot(x, y, z) <= kMaxGeoDistanceM))
    throw Error("[" + degrees(p.lon_deg) + ", " + degrees(p.lat_deg) + "] is " +
                degrees(std::hypot(x, y, z) / 1000) + " km from the origin (" + degrees(origin_.lon_deg) +
                ", " + degrees(origin_.lat_deg) +
                "), more than the 1000 km a local frame covers; check the position and the origin");
  return {x, y};
}

LonLat LocalFrame::to_wgs84(const Vec2& p) const {
  if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::hypot(p.x, p.y) <= kMaxGeoDistanceM))
    throw Error("local point [" + degrees(p.x) + ", " + degrees(p.y) +
                "] m is not finite or farther than 1000 km from the origin; only points of a "
                "local frame can be geo-referenced");
  // Find the height z of the tangent-plane point (x, y, z) that lies on the ellipsoid (the
  // inverse of to_local, which drops z). Newton on h(z) with dh/dz ≈ 1 (the normal at the
  // point is within 9° of the frame's Up axis up to 1000 km): z ← z − h. The error shrinks by
  // about (distance/R)² per step, so a few steps reach nanometres.
  double z = 0, lat = 0, lon = 0, h = 0;
  for (int i = 0; i < 20; ++i) {
    projection_->Reverse(p.x, p.y, z, lat, lon, h);
    if (std::fabs(h) < 1e-9) break;
    z -= h;
  }
  if (!(std::fabs(h) < 1e-6))  // never seen within 1000 km; say so rather than be wrong
    throw Error("local point [" + degrees(p.x) + ", " + degrees(p.y) +
                "] m: the conversion to WGS-84 did not converge; this is a bug, please report it");
  return {lon, lat};  // GeographicLib returns lon in [−180, 180]
}

}  // namespace revisit::io::geodesy
