// An inner set eroded by a small square and written in doubles in one step, certified
// exactly: fast where the set's rings can simply be offset, the exact erosion otherwise.
#pragma once

#include "revisit/core/kernel.h"
#include "revisit/core/plain_polygon.h"

namespace revisit::geometry {

/// `set` eroded by the square Q = [−d, d]² (d ≥ 0) and written: `region` ⊕ Q ⊆ set, and the
/// doubles of `written` (RFC 7946 rings, interior-disjoint polygons, each hole in its outer
/// ring) stand for a subset of `region`. Inner, as `set` is.
struct WrittenInset {
  InnerSet region;
  PlainPolygonSet written;
};

/// First the fast way: every ring offset inward in doubles by a micrometre more than d (its
/// edges moved by the square's supporting corner, joined as the erosion joins them), then
/// certified exactly — no edge of `set` meets a written edge swept by Q, no ring of `set`
/// starts inside what is written, and every written polygon starts inside `set`, which
/// together prove region ⊕ Q ⊆ set (see the proof in inset.cpp). Where that fails (a
/// neck or a ring narrower than 2d, a ring that does not stay simple), the exact erosion
/// (erode_square) and its certified writing (to_plain_inside).
WrittenInset written_inset(const InnerSet& set, double d);

}  // namespace revisit::geometry
