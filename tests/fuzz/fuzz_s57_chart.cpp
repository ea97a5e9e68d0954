// libFuzzer target: S-57 cells through GDAL's S-57 driver as `revisit import-chart` reads
// them (io::import::read_s57_chart). A cell is read or refused with revisit::Error naming the file;
// any other exception or a crash is a bug (ours, or GDAL's on a cell we let it open), and so
// is a feature without an id or a point outside [-180, 180] x [-90, 90].
//
// The driver opens files by name: each input is written to a file of this process first.
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "revisit/core/error.h"
#include "revisit/io/import/chart.h"

namespace {

/// This process's cell file, removed at exit.
struct CellFile {
  std::string path = "/tmp/revisit-fuzz-s57-" + std::to_string(getpid()) + ".000";
  ~CellFile() { std::remove(path.c_str()); }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const CellFile cell;
  const std::string& path = cell.path;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  try {
    const revisit::io::import::Chart chart =
        revisit::io::import::read_s57_chart(path, {"WRECKS", "OBSTRN", "UWTROC", "M_QUAL"});
    for (const revisit::io::import::ChartFeature& feature : chart.features) {
      if (feature.lnam.empty()) std::abort();
      for (const auto& ring : feature.rings)
        for (const revisit::io::geodesy::LonLat& p : ring)
          if (!(std::fabs(p.lon_deg) <= 180 && std::fabs(p.lat_deg) <= 90)) std::abort();
    }
  } catch (const revisit::Error& e) {
    if (std::string(e.what()).rfind(path, 0) != 0) std::abort();
  }
  return 0;
}
