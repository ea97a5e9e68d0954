// revisit::io::layers figures — the pieces every figure and layer file is drawn with: styles, the
// landmarks as features and on a figure, a figure's box, numbers as printed.
#pragma once

#include <string>
#include <vector>

#include "revisit/core/box.h"
#include "revisit/core/map.h"
#include "revisit/io/layers/geojson.h"
#include "revisit/io/layers/svg.h"

namespace revisit::io::layers {

/// A figure style: fill colour, stroke colour, stroke width (px), fill opacity.
Style paint(const std::string& fill, const std::string& stroke, double width_px, double fill_opacity);

/// Number for printing: up to 10 significant digits (1e-17 stays 1e-17).
std::string shortest(double v);

/// Number for printing: `decimals` decimals.
std::string fixed(double v, int decimals = 3);

/// The landmark as a feature of layer "landmark" (`role`: "landmark" or "target").
void add_landmark_feature(FeatureCollection& layers, const Landmark& l, const std::string& role);

/// The landmark drawn on a figure, labelled with its id when `label`.
void draw_landmark(SvgFigure& fig, const Landmark& l, const std::string& colour, bool label);

/// A figure box around a set of boxes (xmin, ymin, xmax, ymax), with a margin in metres.
Box figure_box(const std::vector<Box>& boxes, double margin);

}  // namespace revisit::io::layers
