// revisit::interval — a deterministic SIVIA paver (Set Inversion Via Interval Analysis):
// bisects boxes of the plane and asks a three-valued box test which side each box is on.
// Inside / Outside boxes are exactly as certain as the box test's claims; Unknown boxes are
// the undecided ones with max side ≤ eps (the "boundary" layer).
#pragma once

#include <functional>
#include <vector>

#include "revisit/interval/interval.h"

namespace revisit::interval {

/// A set's box test: Inside if the whole (closed) box is proven in the set, Outside if it is
/// proven disjoint from it, Unknown otherwise. Must be deterministic.
using BoxTest = std::function<Certainty(const Box&)>;

/// The result of a paving: three box lists (in the paver's deterministic order) and their
/// areas (m², sums of box areas in doubles: for reports, never for proofs).
struct Paving {
  std::vector<Box> inside;   ///< boxes proven inside the set
  std::vector<Box> outside;  ///< boxes proven disjoint from the set
  std::vector<Box> unknown;  ///< undecided boxes, max side ≤ eps
  double inside_area_m2 = 0;
  double outside_area_m2 = 0;
  double unknown_area_m2 = 0;
  /// Number of box tests evaluated.
  long tests = 0;
};

/// Splits q at the midpoint of its widest side (x on ties) into first (lower half) and
/// second; false when that side holds no double strictly inside.
bool bisect(const Box& q, Box& first, Box& second);

/// Paves `domain` (metres) with `test`: a box the test leaves Unknown is bisected at the
/// midpoint of its widest side (x on ties) until its max side is ≤ eps (metres, > 0); such a
/// box is kept as Unknown. Depth-first, lower half first: two calls give identical lists.
/// Throws revisit::Error if eps ≤ 0 or the domain is empty or not finite.
/// Called now and then by pave (at most every half second, after the first second): the
/// share of the domain's area already settled (in, out or boundary), box tests, seconds.
using PaveProgress = std::function<void(double settled, long tests, double seconds)>;

Paving pave(const Box& domain, double eps, const BoxTest& test, const PaveProgress& progress = {});

}  // namespace revisit::interval
