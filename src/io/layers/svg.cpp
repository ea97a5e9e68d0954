#include "revisit/io/layers/svg.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "revisit/core/error.h"

namespace revisit::io::layers {
namespace {

constexpr double kMarginPx = 16;
constexpr double kTitleBandPx = 30;
constexpr double kScaleBandPx = 40;
constexpr double kLegendRowPx = 20;
constexpr const char* kFont = "Helvetica, Arial, sans-serif";

/// Pixel values with two decimals (a hundredth of a pixel is invisible), trailing zeros cut.
std::string px(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f", v);
  std::string s = buffer;
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  return s == "-0" ? "0" : s;
}

std::string escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string style_attributes(const Style& s, bool with_fill) {
  std::string a;
  a += " fill=\"" + escape(with_fill ? s.fill : "none") + "\"";
  if (with_fill && s.fill != "none" && s.fill_opacity < 1)
    a += " fill-opacity=\"" + px(s.fill_opacity) + "\"";
  a += " stroke=\"" + escape(s.stroke) + "\"";
  if (s.stroke != "none") {
    a += " stroke-width=\"" + px(s.stroke_width_px) + "\"";
    if (s.stroke_opacity < 1) a += " stroke-opacity=\"" + px(s.stroke_opacity) + "\"";
    if (!s.dash.empty()) a += " stroke-dasharray=\"" + escape(s.dash) + "\"";
    a += " stroke-linejoin=\"round\" stroke-linecap=\"round\"";
  }
  return a;
}

std::string text_element(double x, double y, const std::string& text, const TextStyle& t) {
  const char* anchor = t.anchor == Anchor::Start ? "start" : t.anchor == Anchor::Middle ? "middle" : "end";
  std::string e = "<text x=\"" + px(x) + "\" y=\"" + px(y) + "\" font-size=\"" + px(t.size_px) +
                  "\" fill=\"" + escape(t.colour) + "\" text-anchor=\"" + anchor + "\"";
  // paint-order puts the halo under the glyphs instead of over them.
  if (t.halo) e += " stroke=\"#ffffff\" stroke-width=\"3\" stroke-linejoin=\"round\" paint-order=\"stroke\"";
  return e + ">" + escape(text) + "</text>";
}

/// Rough text width for layout (no font metrics here): 0.6 em per character is generous
/// for Helvetica, so legend entries never overlap.
double text_width_px(const std::string& text, double size_px) {
  std::size_t characters = 0;
  for (unsigned char c : text)
    if ((c & 0xC0) != 0x80) ++characters;  // count UTF-8 code points, not bytes
  return 0.6 * size_px * static_cast<double>(characters);
}

/// The largest 1, 2 or 5 × 10^k not above `limit`.
double round_length(double limit) {
  const double decade = std::pow(10.0, std::floor(std::log10(limit)));
  for (double m : {5.0, 2.0, 1.0})
    if (m * decade <= limit) return m * decade;
  return decade;
}

}  // namespace

SvgFigure::SvgFigure(const Box& world_box_m, double width_px) : box_(world_box_m), width_px_(width_px) {
  const double w = box_.xmax - box_.xmin;
  const double h = box_.ymax - box_.ymin;
  if (!std::isfinite(w) || !std::isfinite(h) || !(w > 0) || !(h > 0))
    throw Error("SVG figure: the world box must have a positive finite width and height (got " +
                std::to_string(w) + " m × " + std::to_string(h) + " m); enlarge the box");
  if (!(width_px >= 100) || !std::isfinite(width_px))
    throw Error("SVG figure: width_px must be at least 100 pixels; give a larger width");
  plot_width_px_ = width_px_ - 2 * kMarginPx;
  scale_ = plot_width_px_ / w;
  plot_height_px_ = h * scale_;
}

Vec2 SvgFigure::to_pixel(const Vec2& world_m) const {
  return {(world_m.x - box_.xmin) * scale_, (box_.ymax - world_m.y) * scale_};  // y flipped
}

std::string SvgFigure::path_data(const std::vector<Vec2>& ring, bool close) const {
  std::string d;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Vec2 p = to_pixel(ring[i]);
    d += (i == 0 ? "M" : " L") + px(p.x) + " " + px(p.y);
  }
  if (close && !ring.empty()) d += " Z";
  return d;
}

void SvgFigure::add_polygon_set(const PlainPolygonSet& set, const Style& style) {
  std::string d;
  for (const PlainPolygon& polygon : set) {
    if (polygon.outer.size() < 3) continue;
    d += (d.empty() ? "" : " ") + path_data(polygon.outer, true);
    for (const auto& hole : polygon.holes)
      if (hole.size() >= 3) d += " " + path_data(hole, true);
  }
  if (d.empty()) return;
  // evenodd cuts the holes whatever their winding.
  elements_.push_back("<path d=\"" + d + "\" fill-rule=\"evenodd\"" + style_attributes(style, true) + "/>");
}

void SvgFigure::add_polygon(const std::vector<Vec2>& vertices, const Style& style) {
  add_polygon_set({PlainPolygon{vertices, {}}}, style);
}

void SvgFigure::add_circle(const Vec2& centre, double radius_m, const Style& style) {
  const Vec2 c = to_pixel(centre);
  elements_.push_back("<circle cx=\"" + px(c.x) + "\" cy=\"" + px(c.y) + "\" r=\"" +
                      px(std::fabs(radius_m) * scale_) + "\"" + style_attributes(style, true) + "/>");
}

void SvgFigure::add_polyline(const std::vector<Vec2>& points, const Style& style) {
  if (points.size() < 2) return;
  elements_.push_back("<path d=\"" + path_data(points, false) + "\"" + style_attributes(style, false) + "/>");
}

void SvgFigure::add_arrow(const Vec2& from, const Vec2& to, const Style& style, double head_px) {
  const Vec2 a = to_pixel(from);
  const Vec2 b = to_pixel(to);
  const double length = std::hypot(b.x - a.x, b.y - a.y);
  if (!(length > 0)) return;
  const double ux = (b.x - a.x) / length;
  const double uy = (b.y - a.y) / length;
  const double head = std::min(head_px, 0.6 * length);
  // The shaft stops at the base of the head so a wide stroke does not poke through its tip.
  const Vec2 base{b.x - ux * head, b.y - uy * head};
  elements_.push_back("<path d=\"M" + px(a.x) + " " + px(a.y) + " L" + px(base.x) + " " + px(base.y) + "\"" +
                      style_attributes(style, false) + "/>");
  const double half = 0.45 * head;
  std::string head_style = " fill=\"" + escape(style.stroke) + "\" stroke=\"none\"";
  if (style.stroke_opacity < 1) head_style += " fill-opacity=\"" + px(style.stroke_opacity) + "\"";
  elements_.push_back("<path d=\"M" + px(b.x) + " " + px(b.y) + " L" + px(base.x - uy * half) + " " +
                      px(base.y + ux * half) + " L" + px(base.x + uy * half) + " " + px(base.y - ux * half) +
                      " Z\"" + head_style + "/>");
}

void SvgFigure::add_marker(const Vec2& point, Marker marker, double size_px, const std::string& colour) {
  const Vec2 p = to_pixel(point);
  const double r = size_px / 2;
  // A thin white outline keeps markers visible on top of filled sets.
  const std::string paint = " fill=\"" + escape(colour) + "\" stroke=\"#ffffff\" stroke-width=\"0.8\"";
  std::string e;
  switch (marker) {
    case Marker::Dot:
      e = "<circle cx=\"" + px(p.x) + "\" cy=\"" + px(p.y) + "\" r=\"" + px(r) + "\"" + paint + "/>";
      break;
    case Marker::Square:
      e = "<rect x=\"" + px(p.x - r) + "\" y=\"" + px(p.y - r) + "\" width=\"" + px(size_px) +
          "\" height=\"" + px(size_px) + "\"" + paint + "/>";
      break;
    case Marker::Triangle:
      e = "<path d=\"M" + px(p.x) + " " + px(p.y - r) + " L" + px(p.x + r) + " " + px(p.y + 0.8 * r) + " L" +
          px(p.x - r) + " " + px(p.y + 0.8 * r) + " Z\"" + paint + "/>";
      break;
    case Marker::Diamond:
      e = "<path d=\"M" + px(p.x) + " " + px(p.y - r) + " L" + px(p.x + r) + " " + px(p.y) + " L" + px(p.x) +
          " " + px(p.y + r) + " L" + px(p.x - r) + " " + px(p.y) + " Z\"" + paint + "/>";
      break;
    case Marker::Cross:
      e = "<path d=\"M" + px(p.x - r) + " " + px(p.y - r) + " L" + px(p.x + r) + " " + px(p.y + r) + " M" +
          px(p.x - r) + " " + px(p.y + r) + " L" + px(p.x + r) + " " + px(p.y - r) +
          "\" fill=\"none\" stroke=\"" + escape(colour) +
          "\" stroke-width=\"1.6\" stroke-linecap=\"round\"/>";
      break;
  }
  elements_.push_back(e);
}

void SvgFigure::add_text(const Vec2& point, const std::string& text, const TextStyle& style) {
  const Vec2 p = to_pixel(point);
  elements_.push_back(text_element(p.x + style.dx_px, p.y + style.dy_px, text, style));
}

void SvgFigure::add_legend_entry(const Style& style, const std::string& label) {
  legend_.push_back({style, label});
}

void SvgFigure::add_legend_entry(const std::string& colour, const std::string& label) {
  Style style;
  style.fill = colour;
  style.fill_opacity = 0.5;
  style.stroke = colour;
  add_legend_entry(style, label);
}

namespace {

/// The scale bar (a quarter of the plot's `width_m`, rounded) and the north arrow, below the
/// plot whose bottom is at `plot_bottom` (px).
std::string scale_bar_svg(double width_m, double scale_px_per_m, double plot_width_px, double plot_bottom) {
  std::string svg;
  const double length_m = round_length(0.25 * width_m);
  const double length_px = length_m * scale_px_per_m;
  const double x0 = kMarginPx;
  const double y0 = plot_bottom + 22;
  // Two-tone bar (halves), the cartographic habit: readable on print and screen.
  svg += "<g stroke=\"#222222\" stroke-width=\"0.8\">";
  svg += "<rect x=\"" + px(x0) + "\" y=\"" + px(y0) + "\" width=\"" + px(length_px / 2) +
         "\" height=\"5\" fill=\"#222222\"/>";
  svg += "<rect x=\"" + px(x0 + length_px / 2) + "\" y=\"" + px(y0) + "\" width=\"" + px(length_px / 2) +
         "\" height=\"5\" fill=\"#ffffff\"/></g>\n";
  TextStyle t;
  t.size_px = 11;
  t.halo = false;
  t.anchor = Anchor::Middle;
  svg += text_element(x0, y0 - 4, "0", t) + "\n";
  char label[32];
  std::snprintf(label, sizeof label, "%g m", length_m);
  svg += text_element(x0 + length_px, y0 - 4, label, t) + "\n";
  // North arrow: y is North in the local frame, so it always points up.
  const double nx = kMarginPx + plot_width_px - 10;
  svg += "<path d=\"M" + px(nx) + " " + px(plot_bottom + 8) + " L" + px(nx + 5) + " " + px(plot_bottom + 24) +
         " L" + px(nx) + " " + px(plot_bottom + 20) + " L" + px(nx - 5) + " " + px(plot_bottom + 24) +
         " Z\" fill=\"#222222\"/>\n";
  t.anchor = Anchor::End;
  svg += text_element(nx - 9, plot_bottom + 22, "N", t) + "\n";
  return svg;
}

}  // namespace

std::string SvgFigure::to_string() const {
  const double top = kMarginPx + (title_.empty() ? 0 : kTitleBandPx);
  const double plot_bottom = top + plot_height_px_;
  constexpr double kLegendFontPx = 12;
  constexpr double kSwatchPx = 14;

  // Legend layout: entries flow left to right and wrap within the plot width.
  struct Placed {
    double x, y;
  };
  std::vector<Placed> placed;
  double lx = 0;
  double row = 0;
  for (const LegendEntry& entry : legend_) {
    const double w = kSwatchPx + 6 + text_width_px(entry.label, kLegendFontPx) + 18;
    if (lx > 0 && lx + w > plot_width_px_) {
      lx = 0;
      row += 1;
    }
    placed.push_back({lx, row});
    lx += w;
  }
  const double legend_top = plot_bottom + (scale_bar_ ? kScaleBandPx : 10);
  const double legend_height = legend_.empty() ? 0 : (row + 1) * kLegendRowPx;
  const double height = legend_top + legend_height + kMarginPx;

  std::string svg;
  svg += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + px(width_px_) + "\" height=\"" + px(height) +
         "\" viewBox=\"0 0 " + px(width_px_) + " " + px(height) + "\" font-family=\"" + kFont + "\">\n";
  svg += "<defs><clipPath id=\"plot-area\"><rect x=\"0\" y=\"0\" width=\"" + px(plot_width_px_) +
         "\" height=\"" + px(plot_height_px_) + "\"/></clipPath></defs>\n";
  svg += "<rect x=\"0\" y=\"0\" width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n";
  if (!title_.empty()) {
    TextStyle t;
    t.size_px = 15;
    t.halo = false;
    svg += text_element(kMarginPx, kMarginPx + 18, title_, t) + "\n";
  }
  // World content, clipped to the plot so that nothing spills into the margins.
  svg += "<g transform=\"translate(" + px(kMarginPx) + " " + px(top) + ")\" clip-path=\"url(#plot-area)\">\n";
  for (const std::string& e : elements_) svg += e + "\n";
  svg += "</g>\n";
  svg += "<rect x=\"" + px(kMarginPx) + "\" y=\"" + px(top) + "\" width=\"" + px(plot_width_px_) +
         "\" height=\"" + px(plot_height_px_) +
         "\" fill=\"none\" stroke=\"#888888\" stroke-width=\"0.8\"/>\n";

  if (scale_bar_) svg += scale_bar_svg(box_.xmax - box_.xmin, scale_, plot_width_px_, plot_bottom);

  for (std::size_t i = 0; i < legend_.size(); ++i) {
    const double x = kMarginPx + placed[i].x;
    const double y = legend_top + placed[i].y * kLegendRowPx;
    svg += "<rect x=\"" + px(x) + "\" y=\"" + px(y) + "\" width=\"" + px(kSwatchPx) + "\" height=\"" +
           px(kSwatchPx - 4) + "\"" + style_attributes(legend_[i].style, true) + "/>";
    TextStyle t;
    t.size_px = kLegendFontPx;
    t.halo = false;
    svg += text_element(x + kSwatchPx + 6, y + kSwatchPx - 4, legend_[i].label, t) + "\n";
  }
  svg += "</svg>\n";
  return svg;
}

}  // namespace revisit::io::layers
