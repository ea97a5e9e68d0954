// Weak and strong directional backprojections over a heading cell, and the "reach the goal
// first" set G_j of DESIGN.md §2.4–§2.5 (paper eq. 20–35), as certified polygon sets.
#pragma once

#include "revisit/core/kernel.h"
#include "revisit/registration/registration.h"

namespace revisit::motion {

/// How far the vehicle may travel on a leg: every set is truncated at this length L (a
/// strong backprojection promises a hit within L, a weak one covers every ray up to L).
/// Unbounded legs (the paper) use twice the working domain's diameter, so the truncation is
/// invisible inside the domain (a sweep needs ≤ diam(D) to reach a goal's hull and ≤
/// diam(hull) more to meet it). Bounded legs (max_leg_length_m) use that length.
struct Reach {
  double length_m = 0;   ///< 2·diam(domain) (unbounded) or the maximum leg length
  bool bounded = false;  ///< true when length_m is a hard limit on the leg
};

/// The cone C(Θ) = {t·u(φ) : φ ∈ Θ, 0 ≤ t ≤ length} enclosed in a triangle
/// (0, K·d_a, K·d_b) with widened rational directions (d_a just clockwise of θa, d_b just
/// counter-clockwise of θb) and K such that the far edge is at distance ≥ length (checked
/// exactly): an outer set of the truncated cone.
Polygon cone_triangle(const registration::HeadingCell& cell, double length_m);

/// Outer approximation of WBACK(A, Θ) = {x : ∃φ ∈ Θ, ∃t ∈ [0, L], x + t·u(φ) ∈ A}
/// = A ⊕ (−C(Θ)), of an outer set A: a set that is safe to forbid. With
/// `margin_m` > 0 it is also dilated by the square [−m, m]² (the cone is, before the sum):
/// every point within m of WBACK is in it, so a set that WBACK is removed from stays a margin
/// away from it (a regularized difference keeps the boundary of what it removes).
OuterSet weak_backprojection(const OuterSet& a, const registration::HeadingCell& cell, const Reach& reach,
                             double margin_m = 0);

/// Inner approximation of BACK(A, Θ) = {x : ∀φ ∈ Θ, ∃t ∈ [0, L], x + t·u(φ) ∈ A}, per
/// connected component by the hull-and-pockets formula (exact for convex components, sound
/// for any), then joined; of an inner set A: a set that is safe to guarantee.
InnerSet strong_backprojection(const InnerSet& a, const registration::HeadingCell& cell, const Reach& reach);

/// Where the forbidden areas that cast shadows live: F ⊕ [−m, m]², F = WBACK(A, Θ) less the
/// core K of A, the points y with y − C_m(Θ) ⊆ A (C_m: the cone of the cell, m long). A ray's
/// points before its first point a of A are outside A, and a has the ray's earlier points
/// just behind it, so none of them is in K: a forbidden point met before (or at) the goal
/// lies in F, while forbidden area that the rays meet only once inside A — after the goal's
/// certain detection, as when a wide sonar's detection areas overlap — need not. Outer; m > 0.
OuterSet front_region(const InnerSet& goal_inner, const registration::HeadingCell& cell, const Reach& reach,
                      double margin_m);

/// G_j: inner approximation of the positions from which every ray with a direction in Θ
/// meets `goal_inner` and meets no point of `forbidden_outer` before (or at) its first
/// point of `goal_inner`, nor passes within `margin_m` of such a point. See the proof at its
/// definition.
InnerSet first_hit_set(const InnerSet& goal_inner, const OuterSet& forbidden_outer,
                       const registration::HeadingCell& cell, const Reach& reach,
                       double margin_m = kDefaultMargin_m);

}  // namespace revisit::motion
