// revisit::io::layers SVG — a small figure writer in world metres (local ENU, y up; the SVG is y
// down, so the writer flips). One figure per command, drawn like the paper's figures: white
// background, thin strokes, readable labels with a white halo, a scale bar, a north arrow and a
// legend below the plot.
#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "revisit/core/box.h"
#include "revisit/core/map.h"
#include "revisit/core/plain_polygon.h"

namespace revisit::io::layers {

/// How a shape is painted (SVG colours: names such as "navy" or "#rrggbb").
struct Style {
  std::string fill = "none";       ///< "none" for an outline only
  std::string stroke = "#000000";  ///< "none" for no outline
  double stroke_width_px = 1.0;    ///< pixels, independent of the zoom
  double fill_opacity = 1.0;       ///< 0 (transparent) … 1 (opaque)
  double stroke_opacity = 1.0;     ///< 0 (transparent) … 1 (opaque)
  std::string dash;                ///< SVG stroke-dasharray in pixels, e.g. "4 3"; empty: solid
};

/// Point symbols.
enum class Marker { Dot, Square, Triangle, Diamond, Cross };

/// Horizontal alignment of a text label relative to its anchor point.
enum class Anchor { Start, Middle, End };

/// How a text label is drawn.
struct TextStyle {
  double size_px = 11;             ///< font size in pixels
  std::string colour = "#222222";  ///< text colour
  Anchor anchor = Anchor::Start;   ///< alignment on the anchor point
  double dx_px = 5;                ///< offset from the point, pixels to the right
  double dy_px = -5;               ///< offset from the point, pixels downwards
  bool halo = true;                ///< white outline so labels stay readable over shapes
};

/// An SVG figure of a world box in metres.
class SvgFigure {
 public:
  /// A figure showing `world_box_m` = (xmin, ymin, xmax, ymax) in local metres (the layout of
  /// geometry::bounding_box), `width_px` pixels wide; the height follows the aspect ratio.
  /// Throws revisit::Error for an empty or non-finite box or a width under 100 px.
  explicit SvgFigure(const Box& world_box_m, double width_px = 800);

  /// A title above the plot.
  void set_title(std::string title) { title_ = std::move(title); }

  /// Polygons with holes (any winding; holes are cut out with fill-rule evenodd).
  void add_polygon_set(const PlainPolygonSet& set, const Style& style);
  /// One simple polygon (open ring of vertices, metres).
  void add_polygon(const std::vector<Vec2>& vertices, const Style& style);
  /// A circle of radius `radius_m` metres.
  void add_circle(const Vec2& centre, double radius_m, const Style& style);
  /// An open polyline (metres); its fill is ignored.
  void add_polyline(const std::vector<Vec2>& points, const Style& style);
  /// A straight arrow from `from` to `to` (metres) with a head of `head_px` pixels at `to`,
  /// filled with the stroke colour.
  void add_arrow(const Vec2& from, const Vec2& to, const Style& style, double head_px = 8);
  /// A point symbol `size_px` pixels across, filled with `colour`.
  void add_marker(const Vec2& point, Marker marker, double size_px, const std::string& colour);
  /// A text label at a world point (metres), offset in pixels by the style.
  void add_text(const Vec2& point, const std::string& text, const TextStyle& style = {});
  /// Draws a scale bar (a round length in metres, about a quarter of the width) and a north
  /// arrow below the plot.
  void add_scale_bar() { scale_bar_ = true; }
  /// Adds a legend entry below the plot: a swatch painted with `style`, then `label`.
  void add_legend_entry(const Style& style, const std::string& label);
  /// Adds a legend entry with a swatch of `colour` (half-transparent fill, solid outline).
  void add_legend_entry(const std::string& colour, const std::string& label);

  /// Pixel position of a world point inside the plot area (origin at the plot's top-left
  /// corner, y downwards).
  Vec2 to_pixel(const Vec2& world_m) const;
  /// Pixels per metre.
  double scale_px_per_m() const { return scale_; }

  /// The SVG document (starts with "<svg", ends with "</svg>\n").
  std::string to_string() const;

 private:
  struct LegendEntry {
    Style style;
    std::string label;
  };

  std::string path_data(const std::vector<Vec2>& ring, bool close) const;

  Box box_;
  double width_px_;
  double scale_;  ///< pixels per metre
  double plot_width_px_;
  double plot_height_px_;
  std::string title_;
  std::vector<std::string> elements_;  ///< SVG snippets in plot pixel coordinates
  std::vector<LegendEntry> legend_;
  bool scale_bar_ = false;
};

}  // namespace revisit::io::layers
