// The one place where CGAL kernel, number and polygon-set types are named.
// Everything else in revisit uses these aliases. Include it only from .cpp files that do
// geometry (or from headers whose users do): CGAL headers are heavy to compile.
#pragma once

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_set_2.h>
#include <CGAL/Polygon_with_holes_2.h>

namespace revisit {

/// Exact constructions: the inexact kernel gives wrong Minkowski sums on this workload.
using Kernel = CGAL::Exact_predicates_exact_constructions_kernel;
using FT = Kernel::FT;  ///< exact rational number (lazy)
using Point = Kernel::Point_2;
using Vector = Kernel::Vector_2;
using Segment = Kernel::Segment_2;
using Polygon = CGAL::Polygon_2<Kernel>;
using PolygonWithHoles = CGAL::Polygon_with_holes_2<Kernel>;
/// A general regular planar set (several components, holes), closed under booleans.
using PolygonSet = CGAL::Polygon_set_2<Kernel>;

}  // namespace revisit
