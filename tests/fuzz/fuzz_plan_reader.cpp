// libFuzzer target: the plan.json reader (io::plan::parse_plan) against a fixed small map. A plan
// is read or refused with revisit::Error; any other exception or a crash is a bug, and so is a
// plan that io::plan::plan_json writes and the reader then refuses or reads differently.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "revisit/core/error.h"
#include "revisit/io/plan/plan_file.h"

namespace {

revisit::Map line_map() {
  revisit::Map m;
  m.name = "line";
  m.source = "line.json";
  m.sensor = {2, 15, 20};
  m.motion.heading_error_deg = 5;
  m.motion.speed_mps = 1;
  m.motion.speed_error = 0.1;
  m.start.shape = {{0, 40}};
  revisit::Landmark l1;
  l1.id = "L1";
  l1.shape = {{0, 20}};
  m.landmarks = {l1};
  m.target().id = "T";
  m.target().shape = {{0, 3}};
  return m;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const revisit::Map map = line_map();
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const revisit::io::plan::PlanFile plan = revisit::io::plan::parse_plan(text, "plan.json", map);
    for (const revisit::io::plan::PlanLeg& leg : plan.legs)
      if (leg.to < 0 || leg.to >= revisit::io::plan::landmark_count(map)) std::abort();
    // The writer and the reader agree: what was read is written, read back and written again
    // to the same text (a refusal of the written text would be a bug, thrown out of here).
    const std::string written = revisit::io::plan::plan_json(plan, map);
    if (revisit::io::plan::plan_json(revisit::io::plan::parse_plan(written, "written", map), map) != written)
      std::abort();
  } catch (const revisit::Error& e) {
    if (std::string(e.what()).rfind("plan.json: ", 0) != 0) std::abort();
  }
  return 0;
}
