// libFuzzer target: the map reader (io::map::diagnose_map_text) on any bytes. A map is either
// read or refused with problems; anything else (another exception, a crash, a sanitizer
// report, a problem line without its file) is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "revisit/io/map/map_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const revisit::io::map::MapDiagnosis d = revisit::io::map::diagnose_map_text(text, "fuzz.json");
  if (!d.map && d.problems.empty()) std::abort();  // refused without a word
  for (const std::string& p : d.problems)
    if (p.rfind("fuzz.json: ", 0) != 0 || p.find('\n') != std::string::npos) std::abort();
  return 0;
}
