// revisit::Error — the exception for bad input and misuse; revisit::InternalError — a broken
// invariant of revisit itself (a bug, never the user's input).
#pragma once

#include <stdexcept>
#include <string>
#include <utility>

namespace revisit {

/// The name of a parameter of a library call, as the library spells it (a field or argument
/// name such as "tol_m"), so that a front end can name it its own way: the command line
/// prints its flag ("--tol-m") instead.
struct Parameter {
  std::string name;
};

/// Thrown for bad input and misuse. The message names the file (if any), the feature and the
/// fix, e.g. "maps/a.json: sensor.range_min_m: must be < range_max_m (got 20 ≥ 15)". An error
/// about the value of a parameter names it: Error(Parameter{"tol_m"}, "must be …").
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message), detail_(message) {}

  /// A bad value of `parameter`: what() reads "<name>: <message>", e.g. "tol_m: must be a
  /// positive number of metres".
  Error(Parameter parameter, const std::string& message)
      : std::runtime_error(parameter.name + ": " + message),
        parameter_(std::move(parameter.name)),
        detail_(message) {}

  /// The parameter the error is about; empty when it is about none.
  const std::string& parameter() const { return parameter_; }

  /// The message without the parameter's name: what() when there is no parameter.
  const std::string& detail() const { return detail_; }

 private:
  std::string parameter_;
  std::string detail_;
};

/// Thrown when an invariant of revisit itself fails: a bug to report, not bad input. what()
/// reads "internal: <message>".
class InternalError : public std::logic_error {
 public:
  explicit InternalError(const std::string& message) : std::logic_error("internal: " + message) {}
};

}  // namespace revisit
