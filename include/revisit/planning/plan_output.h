// revisit::planning::plan_file — a Plan as plan.json holds it (io::plan::PlanFile), for the CLI's
// writer and for the tests that simulate a plan through the same file.
#pragma once

#include "revisit/io/plan/plan_file.h"
#include "revisit/planning/planner.h"

namespace revisit::planning {

/// The plan as plan.json holds it, without map_file and parameters (the caller's): Scene
/// indices are the map's (landmarks, then targets); the start leg departs from the start set,
/// or from the start point. `method`: 1 leave while seeing, 2 turn on the spot.
io::plan::PlanFile plan_file(const motion::Scene& scene, const Plan& plan, int method);

}  // namespace revisit::planning
