// heatmap_legend.h — the error heatmap's legend drawn into an image on the CPU, so headless heatmap PNGs carry it
// (the window draws the same legend with ImGui: app/faceplay/error_heatmap.cpp). A dark box along the bottom
// edge holds the title, a colour bar through colormap.h (the shader's Turbo) from 0 at the left to `max` at the right,
// and three tick labels (0, max/2, max, with the unit). Text is stb_easy_font (ASCII, Debian's libstb), scaled by
// 1 / 2 / 3 for images under 400 / 800 / wider pixels; images under 96 px wide get the bar alone.
#pragma once
#include <string>

#include "render/image.h"

namespace fplay::render {

/// Where the legend went, in image pixels (row 0 at the top): its box and the colour bar inside it.
struct LegendPlacement {
  int boxX0 = 0, boxY0 = 0, boxX1 = 0, boxY1 = 0;  ///< [x0, x1) x [y0, y1)
  int barX0 = 0, barY0 = 0, barX1 = 0, barY1 = 0;
  bool text = false;                                ///< labels drawn (the image is wide enough)
};

/// Draws over the bottom of `image`. `max` > 0 (the value at the top of the colour map), `unit` ("mm",
/// "mesh units"), `title` ("|o - o_dense|"). Throws InvalidInput for an image under 16 x 16 pixels or a max that is
/// not finite and positive.
LegendPlacement drawHeatmapLegend(Image& image, float max, const std::string& unit, const std::string& title);

/// The label of a tick value: three significant digits ("0.5", "0.125", "1.2e-05").
std::string legendNumber(float v);

}  // namespace fplay::render
