// The one place where CGAL kernel, number and polygon-set types are named.
// Everything else in revisit uses these aliases. Include it only from .cpp files that do
// geometry (or from headers whose users do): CGAL headers are heavy to compile.
#pragma once

#include <CGAL/Arr_segment_traits_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/General_polygon_set_2.h>
#include <CGAL/Gps_segment_traits_2.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_with_holes_2.h>
#include <CGAL/version.h>

#include <utility>
#include <vector>

#include "revisit/core/sided.h"

namespace revisit {

/// Exact constructions: the inexact kernel gives wrong Minkowski sums on this workload.
using Kernel = CGAL::Exact_predicates_exact_constructions_kernel;
using FT = Kernel::FT;  ///< exact rational number (lazy)
using Point = Kernel::Point_2;
using Vector = Kernel::Vector_2;
using Segment = Kernel::Segment_2;
using Polygon = CGAL::Polygon_2<Kernel>;
using PolygonWithHoles = CGAL::Polygon_with_holes_2<Kernel>;
/// CGAL's segment traits for arrangements, with one shortcut: two points that share their
/// representation (the same lazy-exact object, e.g. a curve's end and its vertex) are
/// equal without a comparison. Every boolean operation's overlay asks that of each edge end
/// of both operands (Arr_overlay_traits_2's Construct_min/max_vertex_2); for a point whose
/// coordinates are not doubles the interval filter cannot decide it, and each undecided
/// comparison threw and caught an exception before the exact one: 40 % of a plan's time
/// with an imaging sonar. Identity implies equality, so the answer is the same, exactly.
class SegmentTraits : public CGAL::Arr_segment_traits_2<Kernel> {
 public:
  using Base = CGAL::Arr_segment_traits_2<Kernel>;
  class Equal_2 : public Base::Equal_2 {
   public:
    explicit Equal_2(const Base::Equal_2& base) : Base::Equal_2(base) {}
    using Base::Equal_2::operator();
    bool operator()(const Kernel::Point_2& p, const Kernel::Point_2& q) const {
      return p.rep().identical(q.rep()) || Base::Equal_2::operator()(p, q);
    }
  };
  Equal_2 equal_2_object() const { return Equal_2(Base::equal_2_object()); }
};

using PolygonSetBase = CGAL::General_polygon_set_2<
    CGAL::Gps_segment_traits_2<Kernel, std::vector<Kernel::Point_2>, SegmentTraits>>;

/// A general regular planar set (several components, holes), closed under booleans: CGAL's
/// Polygon_set_2 over SegmentTraits, and movable. CGAL 5.5's polygon sets declare a copy
/// constructor and assignment only, so every std::move, every returned temporary assigned
/// to a variable and every vector growth deep-copied the whole arrangement
/// (Arr_dcel_base::assign, 5–9 % of a plan); a move here hands over the arrangement.
class PolygonSet : public PolygonSetBase {
 public:
  using PolygonSetBase::PolygonSetBase;
  PolygonSet() = default;
  PolygonSet(const PolygonSetBase& other) : PolygonSetBase(other) {}
  PolygonSet(const PolygonSet&) = default;
  PolygonSet& operator=(const PolygonSet&) = default;
  /// `other` is left empty (a valid set with an arrangement and traits of its own).
  PolygonSet(PolygonSet&& other) noexcept : PolygonSetBase() { take(other); }
  PolygonSet& operator=(PolygonSet&& other) noexcept {
    if (this != &other) take(other);
    return *this;
  }
  ~PolygonSet() override = default;

 private:
  // The arrangement points to its traits object: both change hands together (and whether
  // this set owns the traits); the adaptors are rebuilt on the swapped traits. These are
  // General_polygon_set_on_surface_2's protected members as of CGAL 5.5: another release may
  // lay them out differently, so any other is refused here rather than moved wrongly.
  static_assert(CGAL_VERSION_NR >= 1050500000 && CGAL_VERSION_NR < 1050600000,
                "PolygonSet's move is written against CGAL 5.5's General_polygon_set_2; check take()");
  void take(PolygonSet& other) noexcept {
    std::swap(m_traits, other.m_traits);
    std::swap(m_traits_owner, other.m_traits_owner);
    std::swap(m_arr, other.m_arr);
    m_traits_adaptor = CGAL::Arr_traits_adaptor_2<Traits_2>(*m_traits);
    other.m_traits_adaptor = CGAL::Arr_traits_adaptor_2<Traits_2>(*other.m_traits);
  }
};

/// A polygon set certified inside (⊆) or outside (⊇) the true set it stands for.
using InnerSet = Inner<PolygonSet>;
using OuterSet = Outer<PolygonSet>;

}  // namespace revisit
