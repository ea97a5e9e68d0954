// Tests of the check module and of the interval ray tests (BACK, WBACK, first-hit sets):
// the certified polygons and the pavings written from the definitions must never contradict
// each other, over a catalogue of every set kind at two polygon tolerances; a corrupted
// polygon must be caught; paving files round-trip; a malformed file is exit 2 with its line.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "revisit/check/crosscheck.h"
#include "revisit/check/sets.h"
#include "revisit/core/error.h"
#include "revisit/geometry/polygon_ops.h"
#include "revisit/geometry/sided_ops.h"
#include "revisit/interval/box_tests.h"
#include "revisit/interval/paver.h"
#include "revisit/interval/ray_tests.h"
#include "revisit/io/map/map_reader.h"
#include "run_binary.h"

namespace {

namespace fs = std::filesystem;
using revisit::Certainty;
using revisit::InOut;
using revisit::Landmark;
using revisit::Map;
using revisit::PolygonSet;
using revisit::Sensor;
using revisit::Vec2;
using namespace revisit::check;
namespace iv = revisit::interval;

// ---- maps of the catalogue -----------------------------------------------------------------

Landmark point(const std::string& id, double x, double y) { return {id, {{x, y}}, 0}; }

Map make_map(const Sensor& sensor, double alpha_deg, std::vector<Landmark> landmarks, Landmark target,
             Vec2 start, std::vector<revisit::Obstacle> obstacles = {}) {
  Map m;
  m.name = "catalogue";
  m.source = "test_check";
  m.sensor = sensor;
  m.motion.heading_error_deg = alpha_deg;
  m.landmarks = std::move(landmarks);
  m.target() = std::move(target);
  m.start.shape = {start};
  m.obstacles = std::move(obstacles);
  return m;
}

// Registration maps: the default map's sensor (Rmin 2, Rmax 15, θ3 20°) and a C-shaped
// polygon landmark; the paper's Fig. 2 sensor for the visibility area.
const Sensor kDefault{2, 15, 20};
const Sensor kFig2{4, 20, 20};
const Landmark kCShape{"C", {{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 3}, {4, 3}, {4, 4}, {0, 4}}, 0};

// Backprojections: the goal T at the origin, the vehicle coming from the north (heading 180,
// i.e. south). The goal's slice of a sensor with Rmin 0 and θ3 ≤ 90° is a convex sector;
// θ3 = 150° with Rmin > 0 gives a C (a 300° annular sector); θ3 = 180° with Rmin > 0 an
// annulus (a goal with a hole).
const Sensor kConvex{0, 6, 20};
const Sensor kCGoal{2, 6, 150};
const Sensor kRing{2, 6, 180};

struct Case {
  std::string name;
  Map map;
  SetQuery query;
  double eps;
  std::string skip;  // non-empty: a known polygon bug (GTEST_SKIP with this message)
};

SetQuery query(SetKind kind, double heading_deg, std::string landmark = "", std::string to = "",
               std::string from = "") {
  SetQuery q;
  q.kind = kind;
  q.heading_deg = heading_deg;
  q.landmark = std::move(landmark);
  q.to = std::move(to);
  q.from = std::move(from);
  return q;
}

std::vector<Case> catalogue() {
  const Map regmaps = make_map(kDefault, 5, {point("P", 31, 108), kCShape, {"E", {{40, 100}}, 0.5}},
                               point("T", 30, 5), {30, 118});
  const Map fig2 = make_map(kFig2, 5, {}, point("T", 0, 0), {0, 10});
  const Map reflex = make_map({1, 6, 135}, 5, {}, point("T", 0, 0), {0, 10});
  auto leg_map = [](const Sensor& s, std::vector<Landmark> others,
                    std::vector<revisit::Obstacle> obstacles = {}) {
    return make_map(s, 2, std::move(others), point("T", 0, 0), {0, 16}, std::move(obstacles));
  };
  const Map default_map = revisit::io::map::read_map(std::string(REVISIT_SOURCE_DIR) + "/maps/default.json");
  const revisit::Obstacle wall{"W", {{-6, 9}, {-2, 9}, {-2, 10}, {-6, 10}}};
  // Real water (issue #27): a current of 0.15 m/s at 1 m/s ± 10 % turns the courses up to
  // asin(0.15 / 0.9) = 9.6° off the heading, and the sonar looks along the heading.
  auto in_current = [](Map m) {
    m.motion.speed_error = 0.1;
    m.motion.current_mps = 0.15;
    return m;
  };
  return {
      {"wback_point_goal_in_a_current", in_current(leg_map(kConvex, {})), query(SetKind::Wback, 180, "", "T"),
       0.25, ""},
      {"back_convex_goal_in_a_current", in_current(leg_map(kConvex, {})), query(SetKind::Back, 180, "", "T"),
       0.25, ""},
      {"backf_forbidden_in_front_in_a_current", in_current(leg_map(kConvex, {point("F", 1, 8)})),
       query(SetKind::Backf, 180, "", "T"), 0.25, ""},
      {"backf_obstacle_and_departure_in_a_current",
       in_current(leg_map(kConvex, {point("D", 0, 14), point("F", 3, 9)}, {wall})),
       query(SetKind::Backf, 180, "", "T", "D"), 0.25, ""},
      {"visibility_fig2", fig2, query(SetKind::Visibility, 90), 0.05, ""},
      {"visibility_reflex_aperture", reflex, query(SetKind::Visibility, 37.5), 0.05, ""},
      {"regmap_point", regmaps, query(SetKind::Regmap, 30, "P"), 0.05, ""},
      {"regmap_point_position_error", regmaps, query(SetKind::Regmap, 300, "E"), 0.1, ""},
      {"regmap_polygon_c_shape", regmaps, query(SetKind::Regmap, 200, "C"), 0.1, ""},
      {"a2d_point", regmaps, query(SetKind::A2d, 0, "P"), 0.1, ""},
      {"a2d_polygon_c_shape", regmaps, query(SetKind::A2d, 0, "C"), 0.1, ""},
      {"wback_point_goal", leg_map(kConvex, {}), query(SetKind::Wback, 180, "", "T"), 0.25, ""},
      {"back_convex_goal", leg_map(kConvex, {}), query(SetKind::Back, 180, "", "T"), 0.25, ""},
      {"back_c_shaped_goal", leg_map(kCGoal, {}), query(SetKind::Back, 180, "", "T"), 0.25, ""},
      {"back_holed_goal", leg_map(kRing, {}), query(SetKind::Back, 180, "", "T"), 0.25, ""},
      {"backf_forbidden_in_front", leg_map(kConvex, {point("F", 1, 8)}), query(SetKind::Backf, 180, "", "T"),
       0.25, ""},
      {"backf_forbidden_behind", leg_map(kConvex, {point("B", 0.5, -8)}), query(SetKind::Backf, 180, "", "T"),
       0.25, ""},
      // Seen from up to 3 m north of T: its detection area overlaps the goal's, and a course
      // from the north enters the goal's first (no shadow there), one passing T's side not.
      {"backf_forbidden_overlapping_the_goal", leg_map(kConvex, {point("G", 0.5, -3)}),
       query(SetKind::Backf, 180, "", "T"), 0.25, ""},
      {"backf_obstacle_and_departure", leg_map(kConvex, {point("D", 0, 14), point("F", 3, 9)}, {wall}),
       query(SetKind::Backf, 180, "", "T", "D"), 0.25, ""},
      // A real leg of the default map (21 landmarks, revisit backproject's example).
      {"backf_default_map_L1_to_L2", default_map, query(SetKind::Backf, 148.75, "", "L2", "L1"), 0.5, ""},
  };
}

// ---- the catalogue: zero contradictions at two tolerances ------------------------------

class Catalogue : public testing::TestWithParam<Case> {};

TEST_P(Catalogue, PolygonsAndPavingsAgreeAtTwoTolerances) {
  const Case& c = GetParam();
  if (!c.skip.empty()) GTEST_SKIP() << c.skip;
  const SetProblem problem = build_references(c.map, c.query);
  std::vector<iv::Paving> pavings;
  for (const Reference& r : problem.references) pavings.push_back(iv::pave(problem.domain, c.eps, r.test));
  for (double tol : {0.01, 0.1}) {
    SetProblem p = problem;
    p.query.tol_m = tol;
    const InOut<PolygonSet> pair = build_polygons(c.map, p);
    for (std::size_t i = 0; i < pavings.size(); ++i) {
      const CrossCheck r = cross_check(pair, pavings[i]);
      std::printf(
          "[ %s ] tol %.2f %s: X_in %.3f  X_out %.3f  Inside %.3f  Inside+Unknown %.3f m2, %zu "
          "contradictions\n",
          c.name.c_str(), tol, problem.references[i].name.c_str(), r.inner_area_m2, r.outer_area_m2,
          r.inside_area_m2, r.inside_or_unknown_area_m2, r.contradictions.size());
      EXPECT_TRUE(r.inner_in_outer) << c.name;
      for (const Contradiction& k : r.contradictions)
        ADD_FAILURE() << c.name << " tol " << tol << " " << problem.references[i].name << ": "
                      << describe(k.violation) << " box [" << k.box.xmin << ", " << k.box.xmax << "] x ["
                      << k.box.ymin << ", " << k.box.ymax << "] area " << k.area_m2;
      // Not vacuous: both sides claim something, and the brackets overlap sensibly.
      EXPECT_GT(r.inner_area_m2, 0) << c.name;
      EXPECT_GT(r.inside_area_m2, 0) << c.name;
      EXPECT_LE(r.inside_area_m2, r.outer_area_m2 + 1e-6) << c.name;
      EXPECT_LE(r.inner_area_m2, r.inside_or_unknown_area_m2 + 1e-6) << c.name;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(EverySetKind, Catalogue, testing::ValuesIn(catalogue()),
                         [](const testing::TestParamInfo<Case>& info) { return info.param.name; });

// ---- the check can fail ---------------------------------------------------------------

struct Fig2 {
  Map map = make_map(kFig2, 5, {}, point("T", 0, 0), {0, 10});
  SetProblem problem = build_references(map, query(SetKind::Visibility, 90));
  iv::Paving paving = iv::pave(problem.domain, 0.1, problem.references[0].test);
  InOut<PolygonSet> pair = build_polygons(map, problem);
};

const Fig2& fig2() {
  static const Fig2 f;
  return f;
}

TEST(CrossCheck, APolygonShiftedByTwentyCentimetresIsCaught) {
  const Fig2& f = fig2();
  ASSERT_TRUE(cross_check(f.pair, f.paving).agrees());
  const revisit::Vector shift(revisit::FT(0.2), revisit::FT(0));
  // The inner polygon moved 0.2 m East now covers points the paving proved outside V.
  const InOut<PolygonSet> bad_inner{revisit::geometry::translated(f.pair.inner, shift), f.pair.outer};
  const CrossCheck a = cross_check(bad_inner, f.paving);
  EXPECT_FALSE(a.agrees());
  ASSERT_FALSE(a.contradictions.empty());
  for (const Contradiction& k : a.contradictions) EXPECT_EQ(k.violation, Violation::OutsideMeetsInner);
  // The outer polygon moved 0.2 m East leaves Inside boxes sticking out at its West end.
  const InOut<PolygonSet> bad_outer{f.pair.inner, revisit::geometry::translated(f.pair.outer, shift)};
  const CrossCheck b = cross_check(bad_outer, f.paving);
  bool inside_rule = false;
  for (const Contradiction& k : b.contradictions)
    inside_rule = inside_rule || k.violation == Violation::InsideNotInOuter;
  EXPECT_TRUE(inside_rule);
  EXPECT_FALSE(b.inner_in_outer);
  std::printf("[ corrupted ] inner shifted: %zu contradictions; outer shifted: %zu\n",
              a.contradictions.size(), b.contradictions.size());
}

TEST(CrossCheck, BackClaimedAsBackfIsCaughtInTheForbiddenShadow) {
  // BACK ignores the landmark F lying between the approach and the goal; claiming it as the
  // inner BACKF must break the rule "no Outside box meets X_in" inside F's shadow.
  const Map m = make_map(kConvex, 2, {point("F", 1, 8)}, point("T", 0, 0), {0, 16});
  const SetProblem backf = build_references(m, query(SetKind::Backf, 180, "", "T"));
  const SetProblem back = build_references(m, query(SetKind::Back, 180, "", "T"));
  const iv::Paving paving = iv::pave(backf.domain, 0.25, backf.references[0].test);
  const InOut<PolygonSet> honest = build_polygons(m, backf);
  const InOut<PolygonSet> wrong{build_polygons(m, back).inner, honest.outer};
  EXPECT_TRUE(cross_check(honest, paving).agrees());
  const CrossCheck r = cross_check(wrong, paving);
  ASSERT_FALSE(r.contradictions.empty());
  double area = 0;
  for (const Contradiction& k : r.contradictions) {
    EXPECT_EQ(k.violation, Violation::OutsideMeetsInner);
    // The shadow of F lies north of the goal's slice and south of F's detection range.
    EXPECT_GT(k.box.ymax, 0);
    area += k.area_m2;
  }
  EXPECT_GT(area, 1.0);
  std::printf("[ shadow ] BACK as BACKF: %zu contradictions, %.2f m2\n", r.contradictions.size(), area);
}

TEST(CrossCheck, ReportsTheFourAreas) {
  const Fig2& f = fig2();
  const CrossCheck r = cross_check(f.pair, f.paving);
  const double exact = (20.0 * 20 - 4 * 4) * 20 * M_PI / 180;  // 134.041
  EXPECT_LE(r.inner_area_m2, exact);
  EXPECT_GE(r.outer_area_m2, exact);
  EXPECT_LE(r.inside_area_m2, exact);
  EXPECT_GE(r.inside_or_unknown_area_m2, exact);
  EXPECT_NEAR(r.inside_area_m2, f.paving.inside_area_m2, 1e-9);
}

// ---- paving files ----------------------------------------------------------------------

TEST(PavingFile, OurPavingRoundTripsWithTheSameVerdict) {
  const Fig2& f = fig2();
  const std::string text = format_paving(f.paving, "visibility, eps 0.1\nsecond comment line");
  const iv::Paving back = parse_paving(text, "round-trip");
  ASSERT_EQ(back.inside.size(), f.paving.inside.size());
  ASSERT_EQ(back.outside.size(), f.paving.outside.size());
  ASSERT_EQ(back.unknown.size(), f.paving.unknown.size());
  for (std::size_t i = 0; i < back.inside.size(); ++i) ASSERT_TRUE(back.inside[i] == f.paving.inside[i]);
  for (std::size_t i = 0; i < back.unknown.size(); ++i) ASSERT_TRUE(back.unknown[i] == f.paving.unknown[i]);
  EXPECT_TRUE(cross_check(f.pair, back).agrees());
  // The verdict on a corrupted pair is the same too.
  const InOut<PolygonSet> bad{
      revisit::geometry::translated(f.pair.inner, revisit::Vector(0, revisit::FT(0.2))), f.pair.outer};
  EXPECT_EQ(cross_check(bad, back).contradictions.size(), cross_check(bad, f.paving).contradictions.size());
}

TEST(PavingFile, AcceptsCommentsBlankLinesAndTabs) {
  const iv::Paving p = parse_paving(
      "# header\n\n  0 1 0 1 in   # trailing comment\n1\t2\t0\t1\tout\n\n2 3 0 1 boundary\n", "ok.txt");
  EXPECT_EQ(p.inside.size(), 1u);
  EXPECT_EQ(p.outside.size(), 1u);
  EXPECT_EQ(p.unknown.size(), 1u);
  EXPECT_EQ(p.inside_area_m2, 1.0);
}

TEST(PavingFile, MalformedLinesNameTheSourceAndLine) {
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"0 1 0 1 in\n0 1 0 in\n", "bad.txt:2:"}, {"# c\n0 1 0 1 inside\n", "bad.txt:2:"},
      {"\n\n0 1 x 1 out\n", "bad.txt:3:"},      {"1 0 0 1 in\n", "bad.txt:1:"},
      {"0 1 0 nan in\n", "bad.txt:1:"},         {"0 1 0 1e999 in\n", "bad.txt:1:"},
      {"0 1 0 1 in extra\n", "bad.txt:1:"},     {"# only comments\n", "bad.txt: no box"},
  };
  for (const auto& [text, expected] : bad) {
    try {
      parse_paving(text, "bad.txt");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const revisit::Error& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  }
}

// ---- the command line ------------------------------------------------------------------

using CliResult = revisit::testing::RunResult;
CliResult run(const std::string& args) { return revisit::testing::run_revisit(args); }

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("revisit_check_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

const std::string kMap = std::string(REVISIT_SOURCE_DIR) + "/maps/default.json";

TEST(Cli, PaveWritesTheLayersAndCheckAgreesWithItsOwnPaving) {
  const fs::path dir = scratch("pave");
  const CliResult p = run("pave " + kMap + " --set regmap --landmark L1 --heading-deg 30 --eps 0.5 --out " +
                          (dir / "out").string());
  ASSERT_EQ(p.code, 0) << p.output;
  EXPECT_NE(p.output.find("P_in"), std::string::npos) << p.output;
  for (const char* f : {"paving-regmap-p_in.txt", "paving-regmap-p_out.txt", "paving-regmap-p_in.svg",
                        "paving.local.geojson"})
    EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
  std::ifstream in(dir / "out" / "paving.local.geojson");
  const std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const char* needle :
       {"\"layer\":\"paving\"", "\"label\":\"in\"", "\"label\":\"out\"", "\"label\":\"boundary\""})
    EXPECT_NE(json.find(needle), std::string::npos) << needle;
  // Our own paving, written and read back as an external file, gives the same verdict.
  const std::string common = "check " + kMap + " --set regmap --landmark L1 --heading-deg 30 ";
  const CliResult c = run(common + "--paving " + (dir / "out" / "paving-regmap-p_in.txt").string());
  EXPECT_EQ(c.code, 0) << c.output;
  EXPECT_NE(c.output.find("agreement"), std::string::npos) << c.output;
  const CliResult own = run(common + "--eps 0.5");
  EXPECT_EQ(own.code, 0) << own.output;
}

TEST(Cli, AContradictingPavingFileExitsOne) {
  const fs::path dir = scratch("contradiction");
  // A box far from the visibility area claimed "in": it sticks out of X_out.
  std::ofstream(dir / "lie.txt") << "# a lie\n100 101 100 101 in\n";
  const CliResult r =
      run("check " + kMap + " --set visibility --heading-deg 90 --paving " + (dir / "lie.txt").string());
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("CONTRADICTION"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("[100.0000, 101.0000]"), std::string::npos) << r.output;
}

TEST(Cli, AMalformedPavingFileExitsTwoWithItsLineNumber) {
  const fs::path dir = scratch("malformed");
  std::ofstream(dir / "broken.txt") << "# header\n0 1 0 1 in\n0 1 zero 1 out\n";
  const CliResult r =
      run("check " + kMap + " --set visibility --heading-deg 90 --paving " + (dir / "broken.txt").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("broken.txt:3:"), std::string::npos) << r.output;
}

TEST(Cli, BadSetArgumentsExitTwo) {
  for (const std::string args :
       {"--set nonsense --eps 1", "--set regmap --eps 1", "--set back --landmark L1 --to L2 --eps 1",
        "--set visibility --eps 0", "--set regmap --landmark NOPE --eps 1"}) {
    const CliResult r = run("pave " + kMap + " " + args + " --out " + scratch("bad").string() + "/out");
    EXPECT_EQ(r.code, 2) << args << "\n" << r.output;
  }
}

// ---- the interval ray tests against the ray definition on a disk goal -------------------

struct Disk {
  double cx, cy, r;
};

// First t ≥ 0 at which the ray x + t·u(φ) meets the closed disk, or −1 (long double; `slack`
// metres of tolerance in the given direction: + favours a hit, − a miss).
long double first_hit(const Disk& d, long double x, long double y, long double phi_deg, long double slack) {
  const long double phi = phi_deg * 3.14159265358979323846264338327950288L / 180;
  const long double ux = std::cos(phi), uy = std::sin(phi);
  const long double px = x - d.cx, py = y - d.cy;
  const long double r = d.r + slack;
  const long double c = px * px + py * py - r * r;
  if (c <= 0) return 0;
  const long double b = px * ux + py * uy;
  const long double disc = b * b - c;
  if (disc < 0 || b > 0) return -1;
  return -b - std::sqrt(disc);
}

iv::BoxSet disk_set(const Disk& d) {
  const iv::IVec2 c = iv::to_ivec(d.cx, d.cy);
  const iv::Interval r2 = boost::numeric::square(iv::Interval(d.r));
  return {[c, r2](const iv::Box& q) {
            const iv::Interval d2 = iv::norm2(iv::to_ivec(q) - c);
            if (d2.lower() > r2.upper()) return Certainty::Outside;
            if (d2.upper() <= r2.lower()) return Certainty::Inside;
            return Certainty::Unknown;
          },
          iv::Box{d.cx - d.r - 1e-9, d.cx + d.r + 1e-9, d.cy - d.r - 1e-9, d.cy + d.r + 1e-9}};
}

constexpr int kSamples = 2049;  // spacing below the finest sub-direction (cell / 2^10)

TEST(RayTests, BackAndWbackOfADiskAgreeWithTheRayDefinition) {
  const Disk goal{0, 0, 3};
  const iv::HeadingCell cell{-95, -85};  // heading south ± 5°
  const double length = 60;
  const iv::Box domain{-12, 12, -6, 40};
  const iv::Paving back = iv::pave(domain, 0.25, iv::strong_backprojection(disk_set(goal), cell, length));
  const iv::Paving wback = iv::pave(domain, 0.25, iv::weak_backprojection(disk_set(goal), cell, length));
  std::printf("[ rays ] BACK: inside %.2f unknown %.2f; WBACK: inside %.2f unknown %.2f m2\n",
              back.inside_area_m2, back.unknown_area_m2, wback.inside_area_m2, wback.unknown_area_m2);
  ASSERT_GT(back.inside_area_m2, 50);
  ASSERT_GT(wback.inside_area_m2, back.inside_area_m2);
  auto phi = [&](int i) {
    return cell.theta_a_deg + (cell.theta_b_deg - cell.theta_a_deg) * i / (kSamples - 1.0L);
  };
  auto hits = [&](long double x, long double y, long double p, long double slack) {
    const long double t = first_hit(goal, x, y, p, slack);
    return t >= 0 && t <= length + 1e-9;
  };
  for (const iv::Box& b : back.inside)
    for (double x : {b.xmin, b.xmax})
      for (double y : {b.ymin, b.ymax})
        for (int i = 0; i < kSamples; i += 64) ASSERT_TRUE(hits(x, y, phi(i), 1e-9)) << x << " " << y;
  for (const iv::Box& b : back.outside) {
    const long double x = (b.xmin + b.xmax) / 2.0L, y = (b.ymin + b.ymax) / 2.0L;
    bool some_miss = false;
    for (int i = 0; i < kSamples && !some_miss; ++i) some_miss = !hits(x, y, phi(i), -1e-9);
    ASSERT_TRUE(some_miss) << x << " " << y;
  }
  for (const iv::Box& b : wback.inside) {
    const long double x = (b.xmin + b.xmax) / 2.0L, y = (b.ymin + b.ymax) / 2.0L;
    bool some_hit = false;
    for (int i = 0; i < kSamples && !some_hit; ++i) some_hit = hits(x, y, phi(i), 1e-9);
    ASSERT_TRUE(some_hit) << x << " " << y;
  }
  for (const iv::Box& b : wback.outside)
    for (int i = 0; i < kSamples; i += 16)
      ASSERT_FALSE(hits(b.xmin, b.ymax, phi(i), -1e-9)) << b.xmin << " " << b.ymax;
}

TEST(RayTests, FirstHitSetOfADiskWithAForbiddenDiskInFrontAndBehind) {
  const Disk goal{0, 0, 3};
  const Disk front{2.5, 9, 1};    // between the approach and the goal: removes a shadow
  const Disk behind{0, -9, 1.5};  // behind the goal: must remove nothing of BACK
  const iv::HeadingCell cell{-92.5, -87.5};
  const double length = 60;
  const iv::Box domain{-10, 10, -4, 30};
  const iv::BoxSet forbidden = iv::union_of({disk_set(front), disk_set(behind)});
  const iv::Paving g = iv::pave(domain, 0.25, iv::first_hit_set(disk_set(goal), forbidden, cell, length));
  const iv::Paving b = iv::pave(domain, 0.25, iv::strong_backprojection(disk_set(goal), cell, length));
  std::printf("[ rays ] G: inside %.2f unknown %.2f; BACK: inside %.2f m2\n", g.inside_area_m2,
              g.unknown_area_m2, b.inside_area_m2);
  // The front disk removes its shadow (≈ 2 m wide, 15 m long before the goal): G is smaller.
  EXPECT_LT(g.inside_area_m2, b.inside_area_m2 - 10);
  EXPECT_GT(g.inside_area_m2, 0.5 * b.inside_area_m2);
  auto phi = [&](int i) {
    return cell.theta_a_deg + (cell.theta_b_deg - cell.theta_a_deg) * i / (kSamples - 1.0L);
  };
  // Does the ray reach the goal with no forbidden point at or before its first goal point?
  auto good = [&](long double x, long double y, long double p, long double slack) {
    const long double ta = first_hit(goal, x, y, p, slack);
    if (ta < 0 || ta > length + 1e-9) return false;
    for (const Disk& o : {front, behind}) {
      const long double to = first_hit(o, x, y, p, -slack);
      if (to >= 0 && to <= ta) return false;
    }
    return true;
  };
  for (const iv::Box& q : g.inside)
    for (double x : {q.xmin, q.xmax})
      for (double y : {q.ymin, q.ymax})
        for (int i = 0; i < kSamples; i += 64) ASSERT_TRUE(good(x, y, phi(i), 1e-9)) << x << " " << y;
  for (const iv::Box& q : g.outside) {
    const long double x = (q.xmin + q.xmax) / 2.0L, y = (q.ymin + q.ymax) / 2.0L;
    bool some_bad = false;
    for (int i = 0; i < kSamples && !some_bad; ++i) some_bad = !good(x, y, phi(i), -1e-9);
    ASSERT_TRUE(some_bad) << x << " " << y;
  }
  // Behind the goal: the points of BACK right above the goal are still in G (the Fig. 6 defect
  // of eq. 35 would remove them).
  const iv::Box above{-0.5, 0.5, 4, 5};
  EXPECT_EQ(iv::first_hit_set(disk_set(goal), forbidden, cell, length)(above), Certainty::Inside);
}

TEST(RayTests, UnitVectorRangeContainsSampledDirectionsAcrossAxes) {
  for (const auto& [a, b] : std::vector<std::pair<double, double>>{
           {-5, 5}, {85, 95}, {170, 190}, {-100, -80}, {10, 20}, {-92.5, -87.5}}) {
    const iv::IVec2 u = iv::unit_vector_range_deg(a, b);
    for (int i = 0; i <= 1000; ++i) {
      const long double p = (a + (b - a) * i / 1000.0L) * 3.14159265358979323846264338327950288L / 180;
      EXPECT_LE(u.x.lower(), std::cos(p) + 1e-15L);
      EXPECT_GE(u.x.upper(), std::cos(p) - 1e-15L);
      EXPECT_LE(u.y.lower(), std::sin(p) + 1e-15L);
      EXPECT_GE(u.y.upper(), std::sin(p) - 1e-15L);
    }
  }
  EXPECT_EQ(iv::unit_vector_range_deg(-5, 5).x.upper(), 1.0);  // the axis vector at 0° is kept
  EXPECT_THROW(iv::strong_backprojection(iv::empty_set(), {10, 5}, 10), revisit::Error);
  EXPECT_THROW(iv::strong_backprojection(iv::empty_set(), {0, 5}, 0), revisit::Error);
}

}  // namespace
