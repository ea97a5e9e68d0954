// uRevisitSonar: the in-the-loop test's forward-looking sonar. From the simulator's true pose
// (SIM_X, SIM_Y, SIM_HEADING: the helm's grid) it finds every landmark, target and obstacle of
// the map in its beam (the map's sensor: range_min..range_max, ±half_aperture about the heading)
// and posts, as mission.md says the vehicle's detector must:
//   SONAR_DETECTION = "range=R,bearing=B"   when an object enters the beam (no identity); an
//                   object back in the beam within kSameContact_s of leaving it is the same
//                   contact, not a new detection (a detector's tracking: a contact at the beam's
//                   edge flickers as the heading wavers by a tenth of a degree)
//   on SONAR_RESET (a recovery's first leg starts, after its turn): forgets its contacts, so that
//                   whatever is in the beam is posted as entering it at the next scan
// and for the navigator, every scan:
//   SONAR_RETURNS = "range=R,bearing=B,ref_range=R,ref_bearing=B;…"   the nearest point and the
//                   reference point (charted point or first
//                   vertex, as registering the image on the chart gives it) of each object seen
// and, for the test's checks only, SONAR_TRUTH = "id=…,range=…,bearing=…" with each detection.
// Test switches: silent_after_leg = K stops SONAR_DETECTION once REVISIT_LEG > K; then, once
// REVISIT_ABORT is set, late_detection_s later it posts one late detection anyway. miss_leg = K
// with miss_object = ID misses that object's detections while REVISIT_LEG is K (a landmark the
// detector does not see on that pass: the recovery scenario).
// It starts scanning when the dive starts (MOOS_MANUAL_OVERRIDE = false), as mission.md says.
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <iostream>
#include <map>
#include <set>

#include "MOOS/libMOOS/App/MOOSApp.h"
#include "world.h"

using namespace revisit_moos;

namespace {

/// How long (simulated seconds) an object may be out of the beam and still be the same contact.
constexpr double kSameContact_s = 2;

struct Sighting {
  double range = 0, bearing = 0;  ///< of the nearest point of the object in the beam
};

class SonarApp : public CMOOSApp {
 protected:
  bool OnStartUp() override {
    std::string map;
    double lat = 0, lon = 0;
    m_MissionReader.GetValue("LatOrigin", lat);
    m_MissionReader.GetValue("LongOrigin", lon);
    if (!m_MissionReader.GetConfigurationParam("map", map)) return fail("no map = FILE in its block");
    m_MissionReader.GetConfigurationParam("silent_after_leg", silent_after_leg_);
    m_MissionReader.GetConfigurationParam("late_detection_s", late_detection_s_);
    m_MissionReader.GetConfigurationParam("miss_leg", miss_leg_);
    m_MissionReader.GetConfigurationParam("miss_object", miss_object_);
    try {
      world_ = read_world(map, lat, lon);
    } catch (const std::exception& e) {
      return fail(e.what());
    }
    for (const char* v : {"SIM_X", "SIM_Y", "SIM_HEADING", "REVISIT_LEG", "REVISIT_ABORT",
                          "MOOS_MANUAL_OVERRIDE", "SONAR_RESET"})
      Register(v, 0);
    return true;
  }
  bool OnConnectToServer() override {
    for (const char* v : {"SIM_X", "SIM_Y", "SIM_HEADING", "REVISIT_LEG", "REVISIT_ABORT",
                          "MOOS_MANUAL_OVERRIDE", "SONAR_RESET"})
      Register(v, 0);
    return true;
  }
  bool OnNewMail(MOOSMSG_LIST& mail) override {
    for (CMOOSMsg& m : mail) {
      const std::string& k = m.GetKey();
      if (k == "SIM_X") x_ = m.GetDouble(), have_ |= 1;
      if (k == "SIM_Y") y_ = m.GetDouble(), have_ |= 2;
      if (k == "SIM_HEADING") heading_ = m.GetDouble(), have_ |= 4;
      if (k == "REVISIT_LEG" && m.IsDouble()) leg_ = m.GetDouble();
      if (k == "SONAR_RESET") in_beam_.clear(), last_seen_.clear();
      // The dive starts when the operator engages the helm: the sonar reports from then on.
      if (k == "MOOS_MANUAL_OVERRIDE" && m.IsString()) started_ = m.GetString() == "false";
      if (k == "REVISIT_ABORT" && m.IsString() && m.GetString() != "none" && abort_time_ < 0)
        abort_time_ = MOOSTime();
    }
    return true;
  }
  bool Iterate() override {
    if (have_ != 7 || !started_) return true;
    std::set<std::string> now;
    std::string returns;
    for (const Object& o : world_.objects) {
      Sighting s;
      if (!seen(o, s)) continue;
      now.insert(o.id);
      const Point r = o.reference();
      const double rr = std::hypot(r.x - x_, r.y - y_);
      const double rb = angle_diff(std::atan2(r.x - x_, r.y - y_) * 180 / M_PI, heading_);
      returns += (returns.empty() ? "" : ";") +
                 fmt("range=%.3f,bearing=%.3f,ref_range=%.4f,ref_bearing=%.4f", s.range, s.bearing, rr, rb);
      const auto last = last_seen_.find(o.id);
      const bool same_contact = last != last_seen_.end() && MOOSTime() - last->second <= kSameContact_s;
      last_seen_[o.id] = MOOSTime();
      if (in_beam_.count(o.id) || same_contact) continue;
      // A new object in the beam: a detection.
      const bool silent = (silent_after_leg_ > 0 && leg_ > silent_after_leg_) ||
                          (miss_leg_ > 0 && leg_ == miss_leg_ && o.id == miss_object_);
      Notify("SONAR_TRUTH", fmt("id=%s,kind=%s,range=%.3f,bearing=%.3f,posted=%s", o.id.c_str(),
                                o.kind.c_str(), s.range, s.bearing, silent ? "false" : "true"));
      if (!silent) Notify("SONAR_DETECTION", fmt("range=%.3f,bearing=%.3f", s.range, s.bearing));
    }
    in_beam_ = now;
    Notify("SONAR_RETURNS", returns.empty() ? std::string("none") : returns);
    if (late_detection_s_ > 0 && abort_time_ >= 0 && !late_posted_ &&
        MOOSTime() - abort_time_ >= late_detection_s_) {
      Notify("SONAR_TRUTH", std::string("id=late,kind=late,range=5,bearing=0,posted=true"));
      Notify("SONAR_DETECTION", std::string("range=5.000,bearing=0.000"));
      late_posted_ = true;
    }
    return true;
  }

 private:
  bool fail(const std::string& why) {
    std::cerr << "uRevisitSonar: " << why << "\n";
    return false;
  }
  static std::string fmt(const char* f, ...) __attribute__((format(printf, 1, 2))) {
    char buf[512];
    va_list a;
    va_start(a, f);
    std::vsnprintf(buf, sizeof buf, f, a);
    va_end(a);
    return buf;
  }
  bool in_sector(double px, double py, Sighting& s) const {
    const double r = std::hypot(px - x_, py - y_);
    if (r < world_.sonar.range_min_m || r > world_.sonar.range_max_m) return false;
    const double b = angle_diff(std::atan2(px - x_, py - y_) * 180 / M_PI, heading_);
    if (std::fabs(b) > world_.sonar.half_aperture_deg) return false;
    s = {r, b};
    return true;
  }
  /// Whether any point of `o` is in the beam (a polygon's edges sampled every 5 cm), and the
  /// nearest such point.
  bool seen(const Object& o, Sighting& best) const {
    bool any = false;
    auto consider = [&](double px, double py) {
      Sighting s;
      if (in_sector(px, py, s) && (!any || s.range < best.range)) best = s, any = true;
    };
    const std::size_t n = o.points.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Point a = o.points[i];
      if (n == 1) {
        consider(a.x, a.y);
        break;
      }
      const Point b = o.points[(i + 1) % n];
      const int steps = std::max(1, static_cast<int>(std::hypot(b.x - a.x, b.y - a.y) / 0.05));
      for (int t = 0; t < steps; ++t) consider(a.x + (b.x - a.x) * t / steps, a.y + (b.y - a.y) * t / steps);
    }
    return any;
  }

  World world_;
  double x_ = 0, y_ = 0, heading_ = 0, leg_ = 1;
  int have_ = 0;
  double silent_after_leg_ = 0, late_detection_s_ = 0, abort_time_ = -1, miss_leg_ = 0;
  std::string miss_object_;
  bool late_posted_ = false, started_ = false;
  std::set<std::string> in_beam_;
  std::map<std::string, double> last_seen_;  ///< when each object was last in the beam (MOOSTime)
};

}  // namespace

int main(int argc, char* argv[]) {
  if (argc < 2) {
    std::cerr << "usage: uRevisitSonar MISSION.moos [ALIAS]\n";
    return 2;
  }
  SonarApp app;
  app.Run(argc > 2 ? argv[2] : "uRevisitSonar", argv[1]);
  return 0;
}
