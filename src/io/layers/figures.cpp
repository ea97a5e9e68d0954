#include "revisit/io/layers/figures.h"

#include <algorithm>
#include <cstdio>

namespace revisit::io::layers {

Style paint(const std::string& fill, const std::string& stroke, double width_px, double fill_opacity) {
  Style s;
  s.fill = fill;
  s.stroke = stroke;
  s.stroke_width_px = width_px;
  s.fill_opacity = fill_opacity;
  return s;
}

std::string shortest(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

void add_landmark_feature(FeatureCollection& layers, const Landmark& l, const std::string& role) {
  Properties p{{"layer", "landmark"}, {"landmark_id", l.id}, {"label", role}};
  if (l.position_error_m > 0) p.push_back({"position_error_m", l.position_error_m});
  if (l.is_point())
    layers.add_point(l.shape.front(), p);
  else
    layers.add_polygon_set({PlainPolygon{l.shape, {}}}, p);
}

void draw_landmark(SvgFigure& fig, const Landmark& l, const std::string& colour, bool label) {
  if (l.is_point()) {
    fig.add_marker(l.shape.front(), Marker::Dot, 7, colour);
  } else {
    Style s;
    s.fill = colour;
    s.fill_opacity = 0.35;
    s.stroke = colour;
    s.stroke_width_px = 1.5;
    fig.add_polygon(l.shape, s);
  }
  if (label) fig.add_text(l.shape.front(), l.id);
}

Box figure_box(const std::vector<Box>& boxes, double margin) {
  Box b = Box::empty();
  for (const auto& x : boxes) {
    b.xmin = std::min(b.xmin, x.xmin);
    b.ymin = std::min(b.ymin, x.ymin);
    b.xmax = std::max(b.xmax, x.xmax);
    b.ymax = std::max(b.ymax, x.ymax);
  }
  if (!(b.xmin <= b.xmax)) b = Box::corners(-1, -1, 1, 1);
  return b.grown(margin);
}

}  // namespace revisit::io::layers
