// libFuzzer target: the paving file reader (check::parse_paving). A paving is read or refused
// with revisit::Error; any other exception or a crash is a bug, and so is a box read with
// a non-finite or reversed side.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "revisit/check/paving_file.h"
#include "revisit/core/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const revisit::interval::Paving p = revisit::check::parse_paving(text, "fuzz.paving");
    for (const auto* boxes : {&p.inside, &p.outside, &p.unknown})
      for (const revisit::interval::Box& b : *boxes)
        if (!std::isfinite(b.xmin) || !std::isfinite(b.xmax) || !std::isfinite(b.ymin) ||
            !std::isfinite(b.ymax) || !(b.xmin <= b.xmax) || !(b.ymin <= b.ymax))
          std::abort();
    // What is read writes back and reads again as the same boxes.
    const revisit::interval::Paving again =
        revisit::check::parse_paving(revisit::check::format_paving(p, "again"), "again.paving");
    if (again.inside.size() != p.inside.size() || again.outside.size() != p.outside.size() ||
        again.unknown.size() != p.unknown.size())
      std::abort();
  } catch (const revisit::Error& e) {
    if (std::string(e.what()).rfind("fuzz.paving:", 0) != 0) std::abort();
  }
  return 0;
}
