#include "map_json.h"

#include <algorithm>

#include "revisit/io/files/user_file.h"

namespace revisit::io::map::detail {

std::string format_number(double v) {
  std::string s = json(v).dump();  // nlohmann prints the shortest round-trip form
  if (s.size() > 2 && s.compare(s.size() - 2, 2, ".0") == 0) s.resize(s.size() - 2);
  return s;
}

std::string quote_json(const std::string& s) { return "\"" + files::printable(s, 60) + "\""; }

std::string join_keys(const std::vector<std::string>& keys) {
  std::string out;
  for (const std::string& k : keys) out += (out.empty() ? "" : ", ") + k;
  return out;
}

std::string describe(const json& j) {
  switch (j.type()) {
    case json::value_t::null:
      return "null";
    case json::value_t::boolean:
      return j.get<bool>() ? "true" : "false";
    case json::value_t::string:
      return "the string \"" + files::printable(j.get<std::string>(), 37) + "\"";
    case json::value_t::array:
      return "an array of " + std::to_string(j.size()) + (j.size() == 1 ? " element" : " elements");
    case json::value_t::object:
      return "an object";
    case json::value_t::number_float:
      return "the number " + format_number(j.get<double>());
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
      return "the number " + j.dump();
    default:
      return "a value of type " + std::string(j.type_name());
  }
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t substitution = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
      diagonal = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, substitution});
    }
  }
  return row[b.size()];
}

std::string child(const std::string& path, const std::string& key) {
  const std::string k = files::printable(key, 60);
  return path.empty() ? k : path + "." + k;
}

bool DomBuilder::key(std::string& k) {
  Frame& frame = frames_.back();
  frame.key = k;  // so that path() ends with this key
  if (frame.container->contains(k))
    // Not fatal: the document is still well formed, so the rest is read and checked too
    // (the last value is kept, and checked like any other).
    duplicates_.push_back(source_ + ": " + path() + ": the key " + quote_json(k) +
                          " appears twice in the same object; keep only one (JSON readers "
                          "would silently drop one of them)");
  (*frame.container)[k] = nullptr;
  return true;
}

bool DomBuilder::parse_error(std::size_t position, const std::string& last_token, const json::exception& ex) {
  const std::size_t end = std::min(position, text_.size());
  const std::size_t line = 1 + static_cast<std::size_t>(std::count(text_.begin(), text_.begin() + end, '\n'));
  const std::size_t line_start = text_.rfind('\n', end == 0 ? 0 : end - 1);
  // 1-based column of the last character read (nlohmann's convention), at least 1.
  const std::size_t column =
      std::max<std::size_t>(1, line_start == std::string::npos ? end : end - line_start - 1);
  const std::string line_column = "line " + std::to_string(line) + ", column " + std::to_string(column);
  if (ex.id == 406) {  // number overflow: JSON has no NaN/inf literal, so they arrive as 1e999
    // Reported before the number is stored: name the element it would have been.
    const std::string feature = path(/*pending_element=*/true);
    const std::string where = feature.empty() ? line_column : feature + " (" + line_column + ")";
    failure_ = source_ + ": " + where + ": the number " + files::printable(last_token, 40) +
               " is not finite (it overflows a double: JSON has no NaN or infinity); write a "
               "finite number";
    return false;
  }
  // nlohmann says "[json.exception.parse_error.101] parse error at line L, column C: what".
  std::string detail = ex.what();
  const std::size_t bracket = detail.find("] ");
  if (bracket != std::string::npos) detail = detail.substr(bracket + 2);
  const std::size_t colon = detail.find(": ");
  if (detail.rfind("parse error", 0) == 0 && colon != std::string::npos) detail = detail.substr(colon + 2);
  // A syntax error sits between values: the last feature read is only a hint of where.
  const std::string feature = path();
  const std::string where = feature.empty() ? line_column : line_column + " (near " + feature + ")";
  // The detail quotes the text last read: escaped, so that no raw invalid byte is printed.
  detail = files::printable(detail, 300);
  if (detail.find("UTF-8") != std::string::npos)
    failure_ = source_ + ": " + where + ": invalid UTF-8 (" + detail +
               "); save the map as UTF-8 (the file is in another encoding, or damaged)";
  else
    failure_ = source_ + ": " + where + ": invalid JSON: " + detail +
               "; fix the JSON syntax there (a missing comma, quote or bracket is the usual "
               "cause)";
  return false;
}

json* DomBuilder::slot() {
  if (frames_.empty()) return &root_;
  Frame& frame = frames_.back();
  if (frame.container->is_array()) {
    ++frame.count;
    frame.container->push_back(nullptr);
    return &frame.container->back();
  }
  return &(*frame.container)[frame.key];
}

std::string DomBuilder::path(bool pending_element) const {
  std::string out;
  for (std::size_t i = 0; i < frames_.size(); ++i) {
    const Frame& frame = frames_[i];
    if (frame.container->is_array()) {
      const bool innermost = i + 1 == frames_.size();
      if (pending_element && innermost)
        out += "[" + std::to_string(frame.count) + "]";
      else if (frame.count > 0)
        out += "[" + std::to_string(frame.count - 1) + "]";
    } else if (!frame.key.empty()) {
      out = child(out, frame.key);
    }
  }
  return out;
}

}  // namespace revisit::io::map::detail
