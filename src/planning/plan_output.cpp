#include "revisit/planning/plan_output.h"

#include <utility>

#include "revisit/geometry/polygon_ops.h"

namespace revisit::planning {

io::plan::PlanFile plan_file(const motion::Scene& scene, const Plan& plan, int method) {
  io::plan::PlanFile f;
  f.found = plan.status == PlanStatus::Found;
  f.reason = plan.reason;
  f.method = method;
  f.parameters.current_mps = scene.map().motion.current_mps;
  for (const Leg& l : plan.legs) {
    io::plan::PlanLeg leg;
    leg.from = l.from;
    leg.to = l.to;
    leg.heading_deg = l.heading_deg;
    if (l.from >= 0)
      leg.departure = l.written_departure;
    else if (!scene.start_outer()->is_empty())
      leg.departure = geometry::to_plain(scene.start_outer());
    else
      leg.start_point = scene.map().start.shape.front();
    if (l.from >= 0)
      leg.relocation = io::plan::relocation_at(scene.landmark(l.from), l.departure_point, l.clearance_m);
    leg.departure_area_m2 = l.departure_area_m2;
    leg.distance_m = l.distance_m;
    leg.duration_s = l.duration_s;
    leg.timeout_region = l.written_timeout_region;
    leg.miss_robust = l.miss_robust;
    leg.miss_risk = l.miss_robust ? std::string() : l.miss_risk;
    f.legs.push_back(std::move(leg));
  }
  f.tour = plan.tour;
  f.cost_m = plan.cost_m;
  f.candidate_edges = plan.candidate_edges;
  f.evaluated_edges = plan.evaluated_edges;
  return f;
}

}  // namespace revisit::planning
