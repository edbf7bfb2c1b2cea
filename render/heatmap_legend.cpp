// heatmap_legend.cpp — the heatmap legend's layout and painting (heatmap_legend.h): filled rectangles and
// stb_easy_font quads onto a LegendCanvas; the image canvas.
#include "render/heatmap_legend.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/error.h"
#include "core/text.h"
#include "render/colormap.h"

#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wdouble-promotion"
#pragma GCC diagnostic ignored "-Wold-style-cast"
#pragma GCC diagnostic ignored "-Wuseless-cast"
#endif
#include <stb_easy_font.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

namespace fplay::render {

namespace {

using Rgb = std::array<std::uint8_t, 3>;

/// The image as a canvas: each rectangle clipped and blended in place.
class ImageCanvas final : public LegendCanvas {
 public:
  explicit ImageCanvas(Image& img) : img_(img) {}
  void fillRect(int x0, int y0, int x1, int y1, Rgb c, float alpha) override {
    x0 = std::max(x0, 0);
    y0 = std::max(y0, 0);
    x1 = std::min(x1, img_.width);
    y1 = std::min(y1, img_.height);
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) {
        std::uint8_t* p = &img_.pixels[(static_cast<std::size_t>(y) * static_cast<std::size_t>(img_.width) +
                                        static_cast<std::size_t>(x)) * 4];
        for (int k = 0; k < 3; ++k) p[k] = static_cast<std::uint8_t>(std::lround(alpha * c[k] + (1 - alpha) * p[k]));
        p[3] = 255;
      }
  }

 private:
  Image& img_;
};

/// ASCII text with its top-left corner at (x, y), each font pixel `scale` canvas pixels.
void drawText(LegendCanvas& canvas, int x, int y, const std::string& text, int scale, Rgb c) {
  std::vector<char> buf(text.size() * 300 + 64);
  std::string t = text;
  const int quads = stb_easy_font_print(0, 0, t.data(), nullptr, buf.data(), static_cast<int>(buf.size()));
  struct Vertex {
    float x, y, z;
    unsigned char color[4];
  };
  const auto* v = reinterpret_cast<const Vertex*>(buf.data());
  for (int q = 0; q < quads; ++q) {
    const Vertex* a = v + 4 * q;
    const float qx0 = std::min({a[0].x, a[1].x, a[2].x, a[3].x}), qx1 = std::max({a[0].x, a[1].x, a[2].x, a[3].x});
    const float qy0 = std::min({a[0].y, a[1].y, a[2].y, a[3].y}), qy1 = std::max({a[0].y, a[1].y, a[2].y, a[3].y});
    canvas.fillRect(x + static_cast<int>(std::lround(qx0 * scale)), y + static_cast<int>(std::lround(qy0 * scale)),
                    x + static_cast<int>(std::lround(qx1 * scale)), y + static_cast<int>(std::lround(qy1 * scale)), c,
                    1.0f);
  }
}

int textWidth(const std::string& text, int scale) {
  std::string t = text;
  return stb_easy_font_width(t.data()) * scale;
}

int legendScale(int width) { return width < 400 ? 1 : width < 800 ? 2 : 3; }
int legendMargin(int width) { return std::max(2, width / 64); }
int legendBarHeight(int width) { return std::max(3, width / 48); }
int legendTextBoxHeight(int width) {
  const int scale = legendScale(width), pad = 2 * scale + 1, lineH = 7 * scale;
  return pad + lineH + pad + legendBarHeight(width) + pad + lineH + pad;
}

}  // namespace

std::string legendNumber(float v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", static_cast<double>(v));
  return buf;
}

int heatmapLegendRows(int width) { return legendTextBoxHeight(width) + legendMargin(width); }

LegendPlacement paintHeatmapLegend(LegendCanvas& canvas, int width, int height, float max, const std::string& unit,
                                   const std::string& title) {
  if (width < 16 || height < 16)
    throw InvalidInput("heatmap legend: canvas: expected at least 16 x 16 pixels, got " + std::to_string(width) +
                       " x " + std::to_string(height));
  if (!std::isfinite(max) || max <= 0.0f)
    throw InvalidInput("heatmap legend: max: expected a finite value > 0, got " + core::describe(max));
  LegendPlacement p;
  p.text = width >= 96 && height >= 64;
  const int scale = legendScale(width);
  const int margin = legendMargin(width), pad = 2 * scale + 1;
  const int barH = legendBarHeight(width), lineH = 7 * scale;
  p.boxX0 = margin;
  p.boxX1 = p.text ? std::min(width - margin, margin + std::max(width / 2, textWidth(title + " (" + unit + ")", scale) + 2 * pad))
                   : width - margin;
  const int boxH = p.text ? legendTextBoxHeight(width) : barH + 2;
  p.boxY1 = height - margin;
  p.boxY0 = p.boxY1 - boxH;
  canvas.fillRect(p.boxX0, p.boxY0, p.boxX1, p.boxY1, {20, 20, 24}, p.text ? 0.8f : 1.0f);
  const Rgb white{235, 235, 235};
  int y = p.boxY0 + (p.text ? pad : 1);
  if (p.text) {
    drawText(canvas, p.boxX0 + pad, y, title + " (" + unit + ")", scale, white);
    y += lineH + pad;
  }
  p.barX0 = p.boxX0 + (p.text ? pad : 1);
  p.barX1 = p.boxX1 - (p.text ? pad : 1);
  p.barY0 = y;
  p.barY1 = y + barH;
  const int w = std::max(p.barX1 - p.barX0, 1);
  for (int x = p.barX0; x < p.barX1; ++x) {
    const auto c = colormap(static_cast<float>(x - p.barX0) / static_cast<float>(std::max(w - 1, 1)));
    canvas.fillRect(x, p.barY0, x + 1, p.barY1,
                    {static_cast<std::uint8_t>(std::lround(255 * c[0])), static_cast<std::uint8_t>(std::lround(255 * c[1])),
                     static_cast<std::uint8_t>(std::lround(255 * c[2]))},
                    1.0f);
  }
  if (p.text) {
    const int ty = p.barY1 + pad;
    const std::string lo = "0", mid = legendNumber(0.5f * max), hi = legendNumber(max) + " " + unit;
    drawText(canvas, p.barX0, ty, lo, scale, white);
    drawText(canvas, p.barX0 + w / 2 - textWidth(mid, scale) / 2, ty, mid, scale, white);
    drawText(canvas, p.barX1 - textWidth(hi, scale), ty, hi, scale, white);
  }
  return p;
}

LegendPlacement drawHeatmapLegend(Image& img, float max, const std::string& unit, const std::string& title) {
  ImageCanvas canvas(img);
  return paintHeatmapLegend(canvas, img.width, img.height, max, unit, title);
}

}  // namespace fplay::render
