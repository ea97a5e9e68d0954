// Paving files (see paving_file.h): the box list text, written and read. No CGAL.
#include "revisit/check/paving_file.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <sstream>
#include <vector>

#include "revisit/core/error.h"
#include "revisit/io/files/user_file.h"

namespace revisit::check {
namespace {

using interval::Box;

[[noreturn]] void fail(const std::string& source, int line, const std::string& what) {
  throw Error(source + ":" + std::to_string(line) + ": " + what +
              "; expected `xmin xmax ymin ymax in|out|boundary` (metres)");
}

}  // namespace

std::string format_paving(const interval::Paving& paving, const std::string& comment) {
  std::string out;
  std::istringstream lines(comment);
  for (std::string line; std::getline(lines, line);) out += "# " + line + "\n";
  out += "# xmin xmax ymin ymax label  (metres, local ENU; in | out | boundary)\n";
  char buf[160];
  auto emit = [&](const std::vector<Box>& boxes, const char* label) {
    for (const Box& b : boxes) {
      std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g %.17g %s\n", b.xmin, b.xmax, b.ymin, b.ymax, label);
      out += buf;
    }
  };
  emit(paving.inside, "in");
  emit(paving.outside, "out");
  emit(paving.unknown, "boundary");
  return out;
}

interval::Paving parse_paving(const std::string& text, const std::string& source) {
  interval::Paving p;
  std::istringstream in(text);
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    const std::size_t hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    std::istringstream fields(line);
    std::vector<std::string> f{std::istream_iterator<std::string>(fields),
                               std::istream_iterator<std::string>()};
    if (f.empty()) continue;
    if (f.size() != 5) fail(source, number, "expected 5 fields, found " + std::to_string(f.size()));
    double v[4];
    for (int i = 0; i < 4; ++i) {
      const char* s = f[i].c_str();
      char* end = nullptr;
      errno = 0;
      v[i] = std::strtod(s, &end);
      if (end == s || *end != '\0')
        fail(source, number, "'" + io::files::printable(f[i]) + "' is not a number");
      if (!std::isfinite(v[i]))
        fail(source, number, "'" + io::files::printable(f[i]) + "' is not a finite number");
      // ERANGE also flags subnormals (1e-310): finite and exact, a box edge may be there; only a
      // value that underflows to 0 although it is not 0 (1e-400) was read wrong.
      bool nonzero_digit = false;
      for (const char c : f[i]) {
        if (c == 'e' || c == 'E') break;
        nonzero_digit = nonzero_digit || (c >= '1' && c <= '9');
      }
      if (errno == ERANGE && v[i] == 0 && nonzero_digit)
        fail(source, number,
             "'" + io::files::printable(f[i]) + "' underflows to 0 (it is below the smallest double)");
    }
    const Box b{v[0], v[1], v[2], v[3]};
    if (!(b.xmin <= b.xmax) || !(b.ymin <= b.ymax))
      fail(source, number, "xmin > xmax or ymin > ymax (the order is xmin xmax ymin ymax)");
    const std::string& label = f[4];
    if (label == "in") {
      p.inside.push_back(b);
      p.inside_area_m2 += b.area();
    } else if (label == "out") {
      p.outside.push_back(b);
      p.outside_area_m2 += b.area();
    } else if (label == "boundary") {
      p.unknown.push_back(b);
      p.unknown_area_m2 += b.area();
    } else {
      fail(source, number, "unknown label '" + io::files::printable(label) + "' (use in, out or boundary)");
    }
  }
  if (p.inside.empty() && p.outside.empty() && p.unknown.empty())
    throw Error(source +
                ": no box in the paving file; expected lines `xmin xmax ymin ymax "
                "in|out|boundary`");
  return p;
}

interval::Paving read_paving(const std::string& path) {
  return parse_paving(io::files::read_user_file(path, "paving file", io::files::kMaxPavingBytes), path);
}

}  // namespace revisit::check
