// revisit::check — the cross-check of a certified polygon pair against an interval paving
// (DESIGN.md §4), and paving files (ours or another tool's: Codac, ibex, pyibex).
//
// A paving of a set X (Inside boxes ⊆ X, Outside boxes disjoint from X) and a polygon pair
// claiming X_in ⊆ X ⊆ X_out contradict each other when an Inside box sticks out of X_out or
// an Outside box meets the interior of X_in. Both tests are exact (CGAL, rational box
// corners): a contradiction is a bug in one of the two sides, never a rounding artefact.
#pragma once

#include <string>
#include <vector>

#include "revisit/check/paving_file.h"
#include "revisit/core/certainty.h"
#include "revisit/core/kernel.h"
#include "revisit/interval/paver.h"

namespace revisit::check {

/// Which rule a box breaks.
enum class Violation {
  InsideNotInOuter,   ///< an Inside box is not contained in X_out
  OutsideMeetsInner,  ///< an Outside box meets the interior of X_in
};

/// One contradiction: the box (metres), the rule it breaks, and the area (m², rounded to
/// nearest, for reports) of the offending part (box \ X_out, or box ∩ X_in).
struct Contradiction {
  interval::Box box;
  Violation violation;
  double area_m2 = 0;
};

/// The result of a cross-check. Areas in m², rounded to nearest (reports only).
struct CrossCheck {
  double inner_area_m2 = 0;              ///< area(X_in)
  double outer_area_m2 = 0;              ///< area(X_out)
  double inside_area_m2 = 0;             ///< paving Inside
  double inside_or_unknown_area_m2 = 0;  ///< paving Inside ∪ Unknown
  std::vector<Contradiction> contradictions;
  bool inner_in_outer = true;  ///< X_in ⊆ X_out (exact); false is a polygon bug too
  /// True when there is no contradiction and X_in ⊆ X_out.
  bool agrees() const { return contradictions.empty() && inner_in_outer; }
};

/// Cross-checks the pair against the paving (exact: each rule is first tested on the union
/// of the boxes, then box by box only where that union breaks it).
CrossCheck cross_check(const InOut<PolygonSet>& pair, const interval::Paving& paving);

/// "inside not in X_out" / "outside meets X_in".
std::string describe(Violation v);

}  // namespace revisit::check
