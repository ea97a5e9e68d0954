#include "plain_bounds.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "revisit/geometry/polygon_ops.h"

namespace revisit::motion::detail {

namespace {

double cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

}  // namespace

ConvexRing plain_hull_of(std::vector<Vec2> p) {
  std::sort(p.begin(), p.end(),
            [](const Vec2& a, const Vec2& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  if (p.size() < 3) return p;
  ConvexRing h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}

std::vector<Vec2> reversed_arc_cover(double lo, double hi, double r) {
  const int n = std::max(1, static_cast<int>(std::ceil((hi - lo) / 10)));
  const double step = (hi - lo) / n * M_PI / 180;
  const double radius = r / std::cos(step / 2) + 1e-6;
  std::vector<Vec2> points;
  for (int s = 0; s <= n; ++s) {
    const double phi = lo * M_PI / 180 + s * step;
    points.push_back({-radius * std::cos(phi), -radius * std::sin(phi)});
  }
  return points;
}

std::vector<Vec2> plain_vertices(const PolygonSet& set) {
  std::vector<Vec2> vertices;
  for (const PlainPolygon& poly : geometry::to_plain(set))
    vertices.insert(vertices.end(), poly.outer.begin(), poly.outer.end());
  return vertices;
}

ConvexRing plain_hull(const PolygonSet& set) { return plain_hull_of(plain_vertices(set)); }

ConvexRing hull_of_sums(const std::vector<Vec2>& shape, const std::vector<Vec2>& points, double m) {
  std::vector<Vec2> sums;
  for (const Vec2& b : shape)
    for (const Vec2& v : points) {
      if (m > 0) {
        for (const Vec2& d : {Vec2{-m, -m}, Vec2{m, -m}, Vec2{m, m}, Vec2{-m, m}})
          sums.push_back({b.x + v.x + d.x, b.y + v.y + d.y});
      } else {
        sums.push_back({b.x + v.x, b.y + v.y});
      }
    }
  return plain_hull_of(std::move(sums));
}

ConvexRing clip(const ConvexRing& subject, const ConvexRing& clipper) {
  // Two buffers, swapped per clipping edge (the prefilters call this often: no allocation
  // per edge).
  ConvexRing out = subject, in;
  out.reserve(subject.size() + clipper.size());
  in.reserve(subject.size() + clipper.size());
  for (std::size_t i = 0; i < clipper.size() && !out.empty(); ++i) {
    const Vec2 a = clipper[i], b = clipper[(i + 1) % clipper.size()];
    in.swap(out);
    out.clear();
    for (std::size_t j = 0; j < in.size(); ++j) {
      const Vec2 p = in[j], q = in[(j + 1) % in.size()];
      const double cp = cross(a, b, p), cq = cross(a, b, q);
      if (cp >= 0) out.push_back(p);
      if ((cp >= 0) != (cq >= 0)) {
        const double t = cp / (cp - cq);
        out.push_back({p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)});
      }
    }
  }
  return out;
}

double ring_area(const ConvexRing& r) {
  double a = 0;
  for (std::size_t i = 0; i < r.size(); ++i)
    a += r[i].x * r[(i + 1) % r.size()].y - r[(i + 1) % r.size()].x * r[i].y;
  return a / 2;
}

Box box_of(const ConvexRing& r) {
  Box b = Box::empty();
  for (const Vec2& v : r) b.extend(v.x, v.y, 0);
  return b;
}

Box box_of(const PolygonSet& set) {
  auto b = geometry::bounding_box(set);
  return b ? *b : Box::empty();
}

PolygonSet box_set(const Box& b, double margin) {
  return PolygonSet(geometry::box_polygon(FT(b.xmin - margin), FT(b.ymin - margin), FT(b.xmax + margin),
                                          FT(b.ymax + margin)));
}

}  // namespace revisit::motion::detail
