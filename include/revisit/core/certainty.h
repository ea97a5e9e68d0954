// revisit::Certainty and revisit::InOut — three-valued answers and certified set pairs.
#pragma once

#include "revisit/core/sided.h"

namespace revisit {

/// Three-valued membership: a certified answer or an honest "don't know".
enum class Certainty { Inside, Outside, Unknown };

/// A certified pair around an unknown true set X: `inner ⊆ X ⊆ outer`.
/// Guarantees are read only from `inner`; forbidden things only from `outer`.
template <class T>
struct InOut {
  Inner<T> inner;  ///< every point of it is certainly in X
  Outer<T> outer;  ///< every point of X is in it
};

/// How far inside an exact set a guarantee is read, metres (DESIGN.md §10): the default of
/// `--margin-m`. The exact sets are closed, so their boundaries touch what they exclude (the
/// sonar's apex, a forbidden landmark, an obstacle); reading a guarantee a margin inside them
/// never reads it on such a boundary.
inline constexpr double kDefaultMargin_m = 1e-3;

}  // namespace revisit
