// Helpers shared by the io tests (test_io, test_io_outputs).
#pragma once

#include <gtest/gtest.h>

#include <exception>
#include <functional>
#include <string>
#include <vector>

#include "revisit/core/error.h"
#include "revisit/core/plain_polygon.h"

namespace revisit::testing {

/// The message of the revisit::Error thrown by f, or "" (with a test failure) if none.
inline std::string error_message(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw a non-revisit exception: " << e.what();
    return "";
  }
  ADD_FAILURE() << "did not throw";
  return "";
}

/// Twice the signed area of a ring (shoelace about the origin): written independently of the
/// library's, which the tests check.
inline double twice_signed_area(const std::vector<Vec2>& ring) {
  double sum = 0;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Vec2& a = ring[i];
    const Vec2& b = ring[(i + 1) % ring.size()];
    sum += a.x * b.y - b.x * a.y;
  }
  return sum;
}

}  // namespace revisit::testing
