// uRevisitNav: the in-the-loop test's dead-reckoning navigator, the vehicle's NAV_* as the
// helm and pMarinePIDV22 see them.
//   NAV_HEADING  the compass: the true heading (SIM_HEADING on the grid, less grid north's
//                azimuth) plus a constant bias (bias_deg, within ±α per dive)
//   NAV_X/NAV_Y  dead reckoning from the start point: the compass heading (back on the grid) and
//                SIM_SPEED·speed_scale (a speed known within the map's bounds)
//   NAV_SPEED, NAV_DEPTH, NAV_PITCH  from the simulator
// On the detection that ends leg k-1 (SONAR_DETECTION in a leg: its goal, by the plan) it resets
// its position on that landmark (plan.json's legs[k-1].from, leg k's departure landmark), from
// the return of the same scan; while the mission relocates to leg k (REVISIT_PHASE relocate or
// approach, REVISIT_LEG = k) it does so again on every return (SONAR_RETURNS) it associates with
// that landmark (within gate_m plus 12 % of the way since the last fix, and nearest): the landmark's charted
// reference point less ref_range·(sin, cos)(compass + ref_bearing). So relocations are flown on the estimate,
// with the compass bias in the fix, as mission.md describes the vehicle's navigator. For the test's checks it
// posts NAV_TRUTH_ERROR (estimate less truth, metres) and NAV_FIX. With engage_after_s = T it posts
// MOOS_MANUAL_OVERRIDE = false T seconds after it starts (the operator's start of the dive, mission.md). With
// done_file = PATH it writes PATH when the mission has ended (arrived or aborted) and linger_s has passed,
// for the driver.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "MOOS/libMOOS/App/MOOSApp.h"
#include "world.h"

using namespace revisit_moos;

namespace {

class Nav : public CMOOSApp {
 protected:
  bool OnStartUp() override {
    std::string map, plan;
    double lat = 0, lon = 0;
    m_MissionReader.GetValue("LatOrigin", lat);
    m_MissionReader.GetValue("LongOrigin", lon);
    if (!m_MissionReader.GetConfigurationParam("map", map)) return fail("no map = FILE in its block");
    if (!m_MissionReader.GetConfigurationParam("plan", plan)) return fail("no plan = FILE in its block");
    m_MissionReader.GetConfigurationParam("bias_deg", bias_deg_);
    m_MissionReader.GetConfigurationParam("speed_scale", speed_scale_);
    m_MissionReader.GetConfigurationParam("gate_m", gate_m_);
    m_MissionReader.GetConfigurationParam("done_file", done_file_);
    m_MissionReader.GetConfigurationParam("linger_s", linger_s_);
    m_MissionReader.GetConfigurationParam("engage_after_s", engage_after_s_);
    try {
      world_ = read_world(map, lat, lon);
      std::ifstream in(plan);
      const nlohmann::json p = nlohmann::json::parse(in);
      for (const auto& l : p.at("legs")) departures_.push_back(l.at("from").get<std::string>());
    } catch (const std::exception& e) {
      return fail(e.what());
    }
    x_ = world_.start.x;
    y_ = world_.start.y;
    subscribe();
    return true;
  }
  bool OnConnectToServer() override {
    subscribe();
    return true;
  }
  bool OnNewMail(MOOSMSG_LIST& mail) override {
    for (CMOOSMsg& m : mail) {
      const std::string& k = m.GetKey();
      if (k == "SIM_HEADING") sim_heading_ = m.GetDouble(), have_ |= 1;
      if (k == "SIM_SPEED") sim_speed_ = m.GetDouble(), have_ |= 2;
      if (k == "SIM_DEPTH") Notify("NAV_DEPTH", m.GetDouble());
      if (k == "SIM_PITCH") Notify("NAV_PITCH", m.GetDouble());
      if (k == "SIM_X") true_x_ = m.GetDouble();
      if (k == "SIM_Y") true_y_ = m.GetDouble();
      if (k == "REVISIT_PHASE" && m.IsString()) phase_ = m.GetString();
      if (k == "REVISIT_LEG" && m.IsDouble()) leg_ = static_cast<int>(std::lround(m.GetDouble()));
      if (k == "REVISIT_ABORT" && m.IsString()) abort_ = m.GetString();
      // The detection that ends a leg is its goal (the plan guarantees it): the return of the
      // same scan with that range and bearing gives a fix on it that needs no association.
      if (k == "SONAR_DETECTION" && m.IsString() && m.GetString() != "none" &&
          (phase_ == "leg" || phase_ == "dive") &&
          std::sscanf(m.GetString().c_str(), "range=%lf,bearing=%lf", &det_range_, &det_bearing_) == 2)
        await_goal_ = leg_;
      if (k == "SONAR_RETURNS" && m.IsString()) fix(m.GetString());
    }
    return true;
  }
  bool Iterate() override {
    const double now = MOOSTime();
    if (start_time_ < 0) start_time_ = now;
    // The operator's start (mission.md), for the test: engage the helm and the PID.
    if (engage_after_s_ > 0 && !engaged_ && now - start_time_ >= engage_after_s_) {
      Notify("MOOS_MANUAL_OVERRIDE", std::string("false"));
      engaged_ = true;
    }
    if (have_ != 3) {
      last_ = now;
      return true;
    }
    const double dt = last_ > 0 ? now - last_ : 0;
    last_ = now;
    // The heading the navigator believes, on the grid: the compass plus grid north's azimuth.
    const double grid = compass() + world_.north_grid_deg;
    const double v = sim_speed_ * speed_scale_;
    travelled_ += dt * v;
    x_ += dt * v * std::sin(grid * M_PI / 180);
    y_ += dt * v * std::cos(grid * M_PI / 180);
    Notify("NAV_X", x_);
    Notify("NAV_Y", y_);
    Notify("NAV_HEADING", compass());
    Notify("NAV_SPEED", v);
    char err[96];
    std::snprintf(err, sizeof err, "dx=%.4f,dy=%.4f", x_ - true_x_, y_ - true_y_);
    Notify("NAV_TRUTH_ERROR", std::string(err));
    const bool ended = phase_ == "arrived" || (!abort_.empty() && abort_ != "none");
    if (ended && end_time_ < 0) end_time_ = now;
    if (ended && !done_file_.empty() && now - end_time_ >= linger_s_ && !done_) {
      std::ofstream(done_file_) << (phase_ == "arrived" ? "arrived" : abort_) << "\n";
      done_ = true;
    }
    return true;
  }

 private:
  void subscribe() {
    for (const char* v : {"SIM_HEADING", "SIM_SPEED", "SIM_DEPTH", "SIM_PITCH", "SIM_X", "SIM_Y",
                          "REVISIT_PHASE", "REVISIT_LEG", "REVISIT_ABORT", "SONAR_RETURNS"})
      Register(v, 0);
  }
  bool fail(const std::string& why) {
    std::cerr << "uRevisitNav: " << why << "\n";
    return false;
  }
  double compass() const { return wrap360(sim_heading_ - world_.north_grid_deg + bias_deg_); }

  /// Resets the position on a return of the relocation's departure landmark, if one of the
  /// returns is it: its estimated reference point is within gate_m of the charted one and no
  /// other object's is nearer.
  void fix(const std::string& returns) {
    if (have_ != 3 || returns == "none") return;
    // The goal of leg await_goal_ is leg await_goal_ + 1's departure landmark.
    const bool goal = await_goal_ > 0;
    const int next = goal ? await_goal_ + 1 : leg_;
    if (!goal && ((phase_ != "relocate" && phase_ != "approach") || leg_ < 2)) return;
    if (next < 2 || next > static_cast<int>(departures_.size())) {
      await_goal_ = 0;
      return;
    }
    const Object* landmark = world_.find(departures_[next - 1]);
    if (!landmark) return;
    // Later returns are associated by position: within gate_m_ plus what dead reckoning may have
    // drifted since the last fix (12 % of the way: speed error and compass bias).
    const double gate = gate_m_ + 0.12 * travelled_;
    std::stringstream all(returns);
    for (std::string one; std::getline(all, one, ';');) {
      double near_r = 0, near_b = 0, range = 0, bearing = 0;
      if (std::sscanf(one.c_str(), "range=%lf,bearing=%lf,ref_range=%lf,ref_bearing=%lf", &near_r, &near_b,
                      &range, &bearing) != 4)
        continue;
      if (goal && (std::fabs(near_r - det_range_) > 0.002 || std::fabs(near_b - det_bearing_) > 0.002))
        continue;
      const double a = (compass() + world_.north_grid_deg + bearing) * M_PI / 180;
      const double ex = x_ + range * std::sin(a), ey = y_ + range * std::cos(a);
      const Point ref = landmark->reference();
      const double d = std::hypot(ex - ref.x, ey - ref.y);
      if (!goal) {
        if (d > gate) continue;
        bool nearest = true;
        for (const Object& o : world_.objects)
          if (&o != landmark && std::hypot(ex - o.reference().x, ey - o.reference().y) < d) nearest = false;
        if (!nearest) continue;
      }
      x_ = ref.x - range * std::sin(a);
      y_ = ref.y - range * std::cos(a);
      travelled_ = 0;
      if (goal || d > 0.1) {  // the fix on the detection, or one that moved the estimate
        char buf[160];
        std::snprintf(buf, sizeof buf, "leg=%d,landmark=%s,moved=%.4f,%s", next, landmark->id.c_str(), d,
                      goal ? "detection" : "return");
        Notify("NAV_FIX", std::string(buf));
      }
      await_goal_ = 0;
      return;
    }
  }

  World world_;
  std::vector<std::string> departures_;
  double bias_deg_ = 0, speed_scale_ = 1, gate_m_ = 1, linger_s_ = 20;
  std::string done_file_;
  bool done_ = false, engaged_ = false;
  double engage_after_s_ = 0, start_time_ = -1;
  double x_ = 0, y_ = 0, true_x_ = 0, true_y_ = 0, sim_heading_ = 0, sim_speed_ = 0, last_ = -1,
         end_time_ = -1;
  int have_ = 0, leg_ = 1, await_goal_ = 0;
  double det_range_ = 0, det_bearing_ = 0, travelled_ = 0;
  std::string phase_ = "dive", abort_ = "none";
};

}  // namespace

int main(int argc, char* argv[]) {
  if (argc < 2) {
    std::cerr << "usage: uRevisitNav MISSION.moos [ALIAS]\n";
    return 2;
  }
  // --start MAP LAT LON: print the map's start point in the helm frame (for the simulator's
  // start_x/start_y) and exit.
  if (std::string(argv[1]) == "--start" && argc == 5) {
    try {
      const World w = read_world(argv[2], std::atof(argv[3]), std::atof(argv[4]));
      std::printf("%.6f %.6f %.9f\n", w.start.x, w.start.y, w.north_grid_deg);
      return 0;
    } catch (const std::exception& e) {
      std::cerr << "uRevisitNav: " << e.what() << "\n";
      return 2;
    }
  }
  Nav app;
  app.Run(argc > 2 ? argv[2] : "uRevisitNav", argv[1]);
  return 0;
}
