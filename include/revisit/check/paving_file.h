// revisit::check paving files — box lists `xmin xmax ymin ymax in|out|boundary` (ours, or
// another tool's: Codac, ibex, pyibex), written and read. No CGAL: the fuzz target
// (tests/fuzz) links the reader alone.
#pragma once

#include <string>

#include "revisit/interval/paver.h"

namespace revisit::check {

/// Box list text: one line `xmin xmax ymin ymax in|out|boundary` per box (metres, 17
/// significant digits so every double round-trips), after a `#` comment header.
std::string format_paving(const interval::Paving& paving, const std::string& comment);

/// Parses a box list: lines `xmin xmax ymin ymax label`, label in|out|boundary, separated
/// by spaces or tabs; `#` starts a comment; blank lines are ignored. Throws revisit::Error
/// "<source>:<line>: <problem>" on a malformed line (wrong field count, a non-number, a
/// non-finite value or one that underflows to 0 (subnormals such as 1e-310 are kept), xmin > xmax or ymin >
/// ymax, an unknown label) or when there is no box.
interval::Paving parse_paving(const std::string& text, const std::string& source);

/// Reads a box list file (see parse_paving); throws revisit::Error naming the file.
interval::Paving read_paving(const std::string& path);

}  // namespace revisit::check
