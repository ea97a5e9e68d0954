// revisit::Certainty and revisit::InOut — three-valued answers and certified set pairs.
#pragma once

namespace revisit {

/// Three-valued membership: a certified answer or an honest "don't know".
enum class Certainty { Inside, Outside, Unknown };

/// A certified pair around an unknown true set X: `inner ⊆ X ⊆ outer`.
/// Guarantees are read only from `inner`; forbidden things only from `outer`.
template <class T>
struct InOut {
  T inner;  ///< every point of it is certainly in X
  T outer;  ///< every point of X is in it
};

}  // namespace revisit
