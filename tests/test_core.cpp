// Tests of the core module's plain pieces: the heading/angle conversions (units.h), plain
// geometry on doubles, errors that name a parameter.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

#include "revisit/core/error.h"
#include "revisit/core/plain_geometry.h"
#include "revisit/core/units.h"

using namespace revisit;

namespace {

// ---- units -------------------------------------------------------------------------------

TEST(Units, HeadingToInternalAngle) {
  const std::vector<std::pair<double, mpq_class>> cases = {
      {0, 90},   {90, 0},    {180, -90}, {270, 180}, {359, 91},
      {360, 90}, {-90, 180}, {45, 45},   {135, -45}, {0.1, mpq_class(90) - mpq_class(0.1)}};
  for (const auto& [heading, internal] : cases)
    EXPECT_EQ(internal_angle_deg(heading), internal) << "heading " << heading;
}

TEST(Units, InternalAngleToHeading) {
  EXPECT_EQ(heading_deg_from_internal(90), 0.0);
  EXPECT_EQ(heading_deg_from_internal(0), 90.0);
  EXPECT_EQ(heading_deg_from_internal(180), 270.0);
  EXPECT_EQ(heading_deg_from_internal(-180), 270.0);
  EXPECT_EQ(heading_deg_from_internal(-90), 180.0);
  EXPECT_EQ(heading_deg_from_internal(450), 0.0);
  EXPECT_EQ(heading_deg_from_internal(91), 359.0);
  // A hair below North rounds to 360 as a double: it must come out as 0.
  const mpq_class hair = mpq_class(1, 1000000000) * mpq_class(1, 1000000000);  // 1e-18 degree
  EXPECT_EQ(heading_deg_from_internal(mpq_class(90) + hair), 0.0);
}

TEST(Units, HeadingsRoundTripExactly) {
  for (double h = 0; h < 360; h += 0.7) {
    const double back = heading_deg_from_internal(internal_angle_deg(h));
    EXPECT_EQ(back, h) << h;
    const mpq_class theta = internal_angle_deg(h);
    EXPECT_GT(theta, -180);
    EXPECT_LE(theta, 180);
  }
  EXPECT_THROW(internal_angle_deg(std::nan("")), Error);
  EXPECT_THROW(internal_angle_deg(INFINITY), Error);
}

TEST(Units, DoubleConversionsKeepTheirArithmetic) {
  EXPECT_EQ(heading_deg_from_internal_approx(90), 0.0);
  EXPECT_EQ(heading_deg_from_internal_approx(-90), 180.0);
  EXPECT_EQ(heading_deg_from_internal_approx(450.5), 359.5);
  EXPECT_EQ(internal_angle_deg_approx(30), 60.0);
  EXPECT_EQ(radians(180), kPi);
  EXPECT_EQ(degrees(kPi / 2), 90.0);
}

// ---- plain geometry ------------------------------------------------------------------------

TEST(PlainGeometry, AreasCentroidsAndContainment) {
  const std::vector<Vec2> square = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};  // counter-clockwise
  const std::vector<Vec2> clockwise(square.rbegin(), square.rend());
  EXPECT_EQ(signed_ring_area(square), 4.0);
  EXPECT_EQ(signed_ring_area(clockwise), -4.0);
  EXPECT_EQ(ring_area(clockwise), 4.0);
  EXPECT_GT(twice_signed_area(square), 0);
  EXPECT_LT(twice_signed_area(clockwise), 0);
  const PlainPolygon holed{square, {{{0.5, 0.5}, {0.5, 1}, {1, 1}, {1, 0.5}}}};
  EXPECT_EQ(polygon_area(holed), 3.75);
  EXPECT_EQ(centroid(square).x, 1.0);
  EXPECT_EQ(centroid(square).y, 1.0);
  EXPECT_EQ(centroid({{3, 4}}).x, 3.0);
  EXPECT_TRUE(in_ring(square, {1, 1}));
  EXPECT_TRUE(in_ring(square, {2, 1}));  // closed: an edge point is inside
  EXPECT_FALSE(in_ring(square, {2.5, 1}));
  EXPECT_FALSE(in_polygon(holed, {0.75, 0.75}));  // in the hole
  EXPECT_FALSE(in_polygon(holed, {0.5, 0.75}));   // on the hole's edge: left out
  EXPECT_TRUE(in_polygon(holed, {1.5, 1.5}));
  // Winding of a lon/lat ring of a few metres far from the origin: still right.
  const double lon = -81.8, lat = 24.55, d = 2e-5;
  EXPECT_GT(twice_signed_area({{lon, lat}, {lon + d, lat}, {lon + d, lat + d}, {lon, lat + d}}), 0);
}

// ---- errors about parameters --------------------------------------------------------------

TEST(Error, NamesItsParameter) {
  const Error e(Parameter{"tol_m"}, "must be a positive number of metres");
  EXPECT_STREQ(e.what(), "tol_m: must be a positive number of metres");
  EXPECT_EQ(e.parameter(), "tol_m");
  EXPECT_EQ(e.detail(), "must be a positive number of metres");
  const Error plain("maps/a.json: name: is empty; give the map a name");
  EXPECT_EQ(plain.parameter(), "");
  EXPECT_EQ(plain.detail(), plain.what());
}

}  // namespace
