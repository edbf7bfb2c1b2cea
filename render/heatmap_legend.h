// heatmap_legend.h — the error heatmap's legend, laid out and painted by one piece of code onto a LegendCanvas:
// an image on the CPU (drawHeatmapLegend: headless heatmap PNGs carry it) or the window's ImGui draw list
// (app/faceplay/error_heatmap.cpp), so both show the same pixels. A dark box along the bottom edge holds the title,
// a colour bar through colormap.h (the shader's Turbo) from 0 at the left to `max` at the right, and three tick
// labels (0, max/2, max, with the unit). Text is stb_easy_font (ASCII, Debian's libstb) painted as filled quads,
// scaled by 1 / 2 / 3 for canvases under 400 / 800 / wider pixels; canvases under 96 x 64 px get the bar alone.
#pragma once
#include <array>
#include <cstdint>
#include <string>

#include "render/image.h"

namespace fplay::render {

/// Where the legend went, in image pixels (row 0 at the top): its box and the colour bar inside it.
struct LegendPlacement {
  int boxX0 = 0, boxY0 = 0, boxX1 = 0, boxY1 = 0;  ///< [x0, x1) x [y0, y1)
  int barX0 = 0, barY0 = 0, barX1 = 0, barY1 = 0;
  bool text = false;                                ///< labels drawn (the image is wide enough)
};

/// Where the legend's pixels go: filled rectangles [x0, x1) x [y0, y1) in canvas pixels (row 0 at the top), `alpha`
/// of the colour over what is there.
class LegendCanvas {
 public:
  virtual ~LegendCanvas() = default;
  virtual void fillRect(int x0, int y0, int x1, int y1, std::array<std::uint8_t, 3> rgb, float alpha) = 0;
};

/// Paints the legend along the bottom of a width x height canvas (the layout above; nothing outside its box).
/// Throws InvalidInput for a canvas under 16 x 16 pixels or a max that is not finite and positive.
LegendPlacement paintHeatmapLegend(LegendCanvas& canvas, int width, int height, float max, const std::string& unit,
                                   const std::string& title);
/// The rows the legend takes at the bottom of a canvas this wide with text (its box and the margin below it): a
/// window reserves this much and paints a 64-pixel-high canvas shifted up by the rest.
int heatmapLegendRows(int width);

/// Draws over the bottom of `image` (paintHeatmapLegend on the image). `max` > 0 (the value at the top of the colour map), `unit` ("mm",
/// "mesh units"), `title` ("|o - o_dense|"). Throws InvalidInput for an image under 16 x 16 pixels or a max that is
/// not finite and positive.
LegendPlacement drawHeatmapLegend(Image& image, float max, const std::string& unit, const std::string& title);

/// The label of a tick value: three significant digits ("0.5", "0.125", "1.2e-05").
std::string legendNumber(float v);

}  // namespace fplay::render
