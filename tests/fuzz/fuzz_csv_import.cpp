// libFuzzer target: the CSV reader of `revisit import-csv` (io::import::parse_csv_points). Points are
// read or refused with revisit::Error; any other exception or a crash is a bug, and so is an
// id with a control character or over the length limit, or a non-finite coordinate.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "revisit/core/error.h"
#include "revisit/io/import/import.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    for (const revisit::io::import::Charted& c : revisit::io::import::parse_csv_points(text, "fuzz.csv")) {
      if (c.id.empty() || c.id.size() > revisit::io::import::kMaxImportedIdBytes || c.shape.size() != 1)
        std::abort();
      for (const char ch : c.id)
        if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7F) std::abort();
      if (!std::isfinite(c.shape[0].lon_deg) || !std::isfinite(c.shape[0].lat_deg)) std::abort();
    }
  } catch (const revisit::Error& e) {
    if (std::string(e.what()).rfind("fuzz.csv: ", 0) != 0) std::abort();
  }
  return 0;
}
