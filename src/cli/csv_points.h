// The CSV reader of `revisit import-csv` (charted points: a header row naming lon, lat and
// id or name, then one feature per row), apart from the command so that the fuzz target
// (tests/fuzz) links only it. No CGAL.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "import_map.h"

namespace revisit::cli {

/// Longest feature id accepted from an imported file (bytes): ids name layers and table rows.
constexpr std::size_t kMaxImportedIdBytes = 200;

/// The charted points of CSV text (`source` names it in messages): throws revisit::Error naming
/// the file, the line and column and the fix for invalid UTF-8, a missing header column, a
/// field that is not a number of degrees, an id with control characters or over
/// kMaxImportedIdBytes, or an id used twice.
std::vector<Charted> parse_csv_points(const std::string& text, const std::string& source);

/// Throws revisit::Error naming `where` if `id` holds a control character (NUL, newline, tab …)
/// or is longer than kMaxImportedIdBytes (the message shows only its start).
void check_imported_id(const std::string& id, const std::string& where);

}  // namespace revisit::cli
