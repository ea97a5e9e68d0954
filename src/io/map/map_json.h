// How the map reader names JSON values and keys in its messages, and the SAX builder of the
// JSON DOM that knows the feature path being parsed (revisit::io::map::detail, private to
// src/io).
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace revisit::io::map::detail {

using nlohmann::json;

/// Shortest decimal form that reads back as the same double (so messages never show
/// "15 ≥ 15" for a value a hair below 15), without exponent for ordinary values.
std::string format_number(double v);

/// A user string for a message: quoted, control characters escaped, at most 60 characters
/// (a 1 MB id is never copied whole; a cut never splits a UTF-8 character).
std::string quote_json(const std::string& s);

std::string join_keys(const std::vector<std::string>& keys);

/// What a JSON value is, for "got …" in messages.
std::string describe(const json& j);

/// Edit distance, to suggest the known key closest to a typo.
std::size_t edit_distance(const std::string& a, const std::string& b);

/// The feature path of `key` in `path`; a user's key is escaped (a newline or a NUL in a key
/// must not break the one-line message) and shortened.
std::string child(const std::string& path, const std::string& key);

// ---- JSON text → DOM ---------------------------------------------------------------------
// nlohmann's DOM parser loses the position of a number overflow (1e999) and silently keeps
// the last of two equal keys; this SAX builder keeps both and knows the feature path being
// parsed, so even syntax errors say where they are in map terms.

class DomBuilder {
 public:
  DomBuilder(const std::string& text, const std::string& source) : text_(text), source_(source) {}

  bool null() { return put(json(nullptr)); }
  bool boolean(bool v) { return put(json(v)); }
  bool number_integer(json::number_integer_t v) { return put(json(v)); }
  bool number_unsigned(json::number_unsigned_t v) { return put(json(v)); }
  bool number_float(json::number_float_t v, const std::string& /*text*/) { return put(json(v)); }
  bool string(std::string& v) { return put(json(std::move(v))); }
  bool binary(json::binary_t& v) { return put(json::binary(std::move(v))); }
  bool start_object(std::size_t /*elements*/) { return open(json::object()); }
  bool start_array(std::size_t /*elements*/) { return open(json::array()); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }

  bool key(std::string& k);

  bool parse_error(std::size_t position, const std::string& last_token, const json::exception& ex);

  json& root() { return root_; }

  /// The syntax error that stopped the parse, if any.
  const std::optional<std::string>& failure() const { return failure_; }

  /// Keys given twice in one object (the parse went on).
  const std::vector<std::string>& duplicates() const { return duplicates_; }

 private:
  struct Frame {
    json* container;    ///< stable: a parent never grows while a child is open
    std::string key;    ///< object: the key whose value comes next
    std::size_t count;  ///< array: elements started so far
  };

  json* slot();

  bool put(json v) {
    *slot() = std::move(v);
    return true;
  }

  bool open(json v) {
    json* s = slot();
    *s = std::move(v);
    frames_.push_back(Frame{s, "", 0});
    return true;
  }

  bool close() {
    frames_.pop_back();
    return true;
  }

  /// The feature path being parsed, e.g. landmarks[3].polygon[2]: the last element started,
  /// or with `pending_element` the one about to start in the innermost array.
  std::string path(bool pending_element = false) const;

  const std::string& text_;

  const std::string& source_;

  json root_;

  std::vector<Frame> frames_;

  std::optional<std::string> failure_;

  std::vector<std::string> duplicates_;
};

}  // namespace revisit::io::map::detail
