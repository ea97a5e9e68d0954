// A user's program: plans the map given and prints what a user reads from the result.
#include <revisit/revisit.h>

#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer MAP\n");
    return 2;
  }
  try {
    const revisit::Map map = revisit::load_map(argv[1]);
    const revisit::PlanResult plan = revisit::plan(map, {});
    std::printf("revisit %s: %s, %zu legs, %zu bytes of plan.json\n", revisit::version().c_str(),
                plan.found() ? "found" : "no plan", plan.file.legs.size(), plan.json.size());
    return plan.found() ? 0 : 1;
  } catch (const revisit::Error& e) {
    std::fprintf(stderr, "bad input: %s\n", e.what());
    return 2;
  }
}
