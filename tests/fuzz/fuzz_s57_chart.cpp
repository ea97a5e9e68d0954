// libFuzzer target: S-57 cells through GDAL's S-57 driver as `revisit import-chart` reads
// them (io::import::read_s57_chart), with or without an update file. A cell is read or refused
// with revisit::Error naming the cell or its update; any other exception or a crash is a bug
// (ours, or GDAL's on a cell we let it open), and so is a feature without an id or a point
// outside [-180, 180] x [-90, 90].
//
// The driver opens files by name: each input is written to files of this process first.
//   - An input starting with 'U' is a cell and its update: the next two bytes are the cell's
//     length n (big-endian, cut to what is left), the n bytes after them the cell (.000), the
//     rest its update (.001, beside it), so that the update checks of io/import/chart.cpp and
//     GDAL's update path run. The update is removed after each input.
//   - Any other input is the cell alone. An ISO 8211 file starts with a digit (its record
//     length), so a plain cell, such as the seeds of corpus/s57_chart, is read as one.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "revisit/core/error.h"
#include "revisit/io/import/chart.h"

namespace {

/// This process's cell file and the name of its first update, removed at exit.
struct CellFiles {
  std::string stem = "/tmp/revisit-fuzz-s57-" + std::to_string(getpid());
  std::string cell = stem + ".000", update = stem + ".001";
  ~CellFiles() {
    std::remove(cell.c_str());
    std::remove(update.c_str());
  }
};

void write_file(const std::string& path, const std::uint8_t* data, std::size_t size) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
}

bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

}  // namespace

/// GDAL's own leaks are not reported. The update seed shows one: S57Reader::FindAndApplyUpdates
/// (GDAL 3.6, Debian) leaks the CPLStrdup'ed name of an update it fails to apply (31 bytes,
/// "/tmp/revisit-fuzz-s57-NNNN.001" and its NUL; seen with ASAN_OPTIONS=fast_unwind_on_malloc=0).
/// The system's libgdal has no frame pointers, so the fast unwinder stops inside it and that one
/// function cannot be named; with the slow one this target ran 23 inputs a second, against 775
/// with the fast one (15 s from the seeds, leak checks off). So every leak allocated inside
/// libgdal is suppressed; a leak allocated by revisit's code (its frames above malloc) is still
/// reported, and ASan's other checks hold in GDAL too.
extern "C" const char* __lsan_default_suppressions() { return "leak:libgdal.so\n"; }

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const CellFiles files;
  const bool with_update = size >= 3 && data[0] == 'U';
  if (with_update) {
    const std::size_t n = std::min<std::size_t>((std::size_t{data[1]} << 8) | data[2], size - 3);
    write_file(files.cell, data + 3, n);
    write_file(files.update, data + 3 + n, size - 3 - n);
  } else {
    write_file(files.cell, data, size);
  }
  try {
    const revisit::io::import::Chart chart =
        revisit::io::import::read_s57_chart(files.cell, {"WRECKS", "OBSTRN", "UWTROC", "M_QUAL"});
    for (const revisit::io::import::ChartFeature& feature : chart.features) {
      if (feature.lnam.empty()) std::abort();
      for (const auto& ring : feature.rings)
        for (const revisit::io::geodesy::LonLat& p : ring)
          if (!(std::fabs(p.lon_deg) <= 180 && std::fabs(p.lat_deg) <= 90)) std::abort();
    }
  } catch (const revisit::Error& e) {
    const std::string message = e.what();
    if (!starts_with(message, files.cell) && !(with_update && starts_with(message, files.update)))
      std::abort();
  }
  if (with_update) std::remove(files.update.c_str());
  return 0;
}
