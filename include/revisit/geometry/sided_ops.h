// The operations that keep a certified set's side (core/sided.h), on top of the exact ones
// of polygon_ops.h. X, Y are the true sets the operands stand for; every operation is
// monotone in each operand the way its side needs:
//   inner ∩ inner ⊆ X ∩ Y          outer ∩ outer ⊇ X ∩ Y        outer ∪ outer ⊇ X ∪ Y
//   inner \ outer ⊆ X \ Y          erosion of inner ⊆ X ⊖ Q     dilation of outer ⊇ X ⊕ Q
//   S ∩ B keeps the side of S for X ∩ B (B exact); a translation or a rotation keeps either side.
#pragma once

#include <vector>

#include "revisit/core/kernel.h"
#include "revisit/geometry/polygon_ops.h"

namespace revisit::geometry {

inline InnerSet intersection(const InnerSet& a, const InnerSet& b) {
  return InnerSet(intersection(a.get(), b.get()));
}
inline OuterSet intersection(const OuterSet& a, const OuterSet& b) {
  return OuterSet(intersection(a.get(), b.get()));
}
inline InnerSet difference(const InnerSet& a, const OuterSet& b) {
  return InnerSet(difference(a.get(), b.get()));
}
/// S ∩ B for an exact region B (a box, a domain): the same side, of X ∩ B.
inline InnerSet clipped(const InnerSet& s, const PolygonSet& exact) {
  return InnerSet(intersection(s.get(), exact));
}
inline OuterSet clipped(const OuterSet& s, const PolygonSet& exact) {
  return OuterSet(intersection(s.get(), exact));
}
inline InnerSet translated(const InnerSet& s, const Vector& v) { return InnerSet(translated(s.get(), v)); }
inline OuterSet translated(const OuterSet& s, const Vector& v) { return OuterSet(translated(s.get(), v)); }
inline InnerSet rotated_quarter_turns(const InnerSet& s, int turns) {
  return InnerSet(rotated_quarter_turns(s.get(), turns));
}
inline OuterSet rotated_quarter_turns(const OuterSet& s, int turns) {
  return OuterSet(rotated_quarter_turns(s.get(), turns));
}
/// Erosion by the square [−m, m]² (exact): inner stays inner, m inside it.
inline InnerSet erode_square(const InnerSet& s, double m) { return InnerSet(erode_square(s.get(), m)); }
/// Dilation by the square [−m, m]² (exact): outer stays outer.
inline OuterSet dilate_square(const OuterSet& s, double m) { return OuterSet(dilate_square(s.get(), m)); }
inline OuterSet join(const OuterSet& a, const OuterSet& b) { return OuterSet(join(a.get(), b.get())); }
/// The union of outer sets (bulk).
inline OuterSet join_all(const std::vector<const OuterSet*>& sets) {
  std::vector<const PolygonSet*> plain;
  for (const OuterSet* s : sets) plain.push_back(&s->get());
  return OuterSet(join_all(plain));
}

}  // namespace revisit::geometry
