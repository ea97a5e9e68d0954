// The CSV reader of `revisit import-csv` (see io/import/import.h), apart from the other importers so
// that the fuzz target (tests/fuzz) links only it.
#include "revisit/io/import/import.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <optional>
#include <sstream>

#include "revisit/core/error.h"
#include "revisit/io/files/user_file.h"

namespace revisit::io::import {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

/// Splits one CSV record (RFC 4180 quoting: "a ""quoted"", field"); false on an open quote.
bool split_csv(const std::string& line, std::vector<std::string>& fields) {
  fields.assign(1, "");
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"')
        fields.back() += '"', ++i;
      else if (c == '"')
        quoted = false;
      else
        fields.back() += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  for (std::string& f : fields) f = trim(f);
  return !quoted;
}

double parse_degrees(const std::string& text, const std::string& where, const std::string& column) {
  std::size_t used = 0;
  double v = NAN;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty() || !std::isfinite(v))
    throw Error(where + ": column " + column + ": \"" + files::printable(text) +
                "\" is not a number; give decimal degrees (WGS-84), e.g. -81.7935540");
  return v;
}

}  // namespace

void check_imported_id(const std::string& id, const std::string& where) {
  for (const char c : id)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F)
      throw Error(where + ": the id \"" + files::printable(id) +
                  "\" holds a control character (NUL, newline, tab …), which would break the map's "
                  "layers and the plan's tables; remove it from the id");
  if (id.size() > kMaxImportedIdBytes)
    throw Error(where + ": the id \"" + files::printable(id) + "\" is longer than " +
                std::to_string(kMaxImportedIdBytes) + " bytes; give it a shorter name");
}

std::vector<Charted> parse_csv_points(const std::string& text, const std::string& path) {
  const std::size_t bad = files::invalid_utf8_at(text);
  if (bad != std::string::npos)
    throw Error(path + ": " + files::line_column(text, bad) +
                ": invalid UTF-8 (the file is in another encoding, or damaged); save the CSV as UTF-8");
  std::istringstream in(text);
  std::string line;
  std::vector<std::string> fields;
  if (!std::getline(in, line) || !split_csv(line, fields))
    throw Error(path +
                ": line 1: no header row; the first line must name the columns, e.g. lon,lat,kind,name");
  if (!fields.empty() && fields[0].rfind("\xEF\xBB\xBF", 0) == 0) fields[0].erase(0, 3);  // UTF-8 BOM
  const std::vector<std::string> header = fields;
  std::optional<std::size_t> lon, lat, id;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const std::string h = lower(fields[i]);
    if (h == "lon" || h == "longitude" || h == "long")
      lon = i;
    else if (h == "lat" || h == "latitude")
      lat = i;
    else if (h == "id" || (h == "name" && !id))
      id = i;
  }
  if (!lon || !lat)
    throw Error(path + ": line 1: the header \"" + files::printable(trim(line), 80) + "\" has no " +
                (!lon ? "lon" : "lat") +
                " column; name the columns lon and lat (decimal degrees, WGS-84), plus id or name");
  std::vector<Charted> rows;
  std::map<std::string, std::size_t> seen;
  for (std::size_t number = 2; std::getline(in, line); ++number) {
    if (trim(line).empty()) continue;
    const std::string where = path + ": line " + std::to_string(number);
    if (!split_csv(line, fields)) throw Error(where + ": a quoted field is not closed; close the quote");
    const std::size_t needed = std::max({*lon, *lat, id.value_or(0)}) + 1;
    if (fields.size() < needed)
      throw Error(where + ": " + std::to_string(fields.size()) + " fields, the header has at least " +
                  std::to_string(needed) + "; give every column on every row");
    Charted c;
    c.where = where;
    c.id = id && !fields[*id].empty() ? fields[*id] : "P" + std::to_string(number);
    check_imported_id(c.id, where + ": column " + (id && lower(header[*id]) == "name" ? "name" : "id"));
    c.shape = {{parse_degrees(fields[*lon], where, "lon"), parse_degrees(fields[*lat], where, "lat")}};
    const auto [it, inserted] = seen.emplace(c.id, number);
    if (!inserted)
      throw Error(where + ": id \"" + c.id + "\" is already used on line " + std::to_string(it->second) +
                  "; every charted feature needs its own id");
    rows.push_back(std::move(c));
  }
  if (rows.empty())
    throw Error(path + ": no feature rows after the header; export at least one charted feature");
  return rows;
}

}  // namespace revisit::io::import
