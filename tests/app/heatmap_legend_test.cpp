// heatmap_legend_test.cpp — the legend drawn into images (render/heatmap_legend.h): the colour bar runs through the
// colour map from 0 (left) to max (right), labels are drawn when the image is wide enough, bad input is refused.
#include <catch2/catch.hpp>
#include <algorithm>
#include <array>
#include <vector>
#include <cmath>

#include "core/error.h"
#include "render/colormap.h"
#include "render/heatmap_legend.h"
#include "render/image.h"

using namespace fplay;

namespace {
render::Image grey(int w, int h) {
  render::Image img;
  img.width = w;
  img.height = h;
  img.pixels.assign(static_cast<std::size_t>(w) * h * 4, 128);
  return img;
}
const std::uint8_t* px(const render::Image& img, int x, int y) {
  return &img.pixels[(static_cast<std::size_t>(y) * img.width + x) * 4];
}
bool near(const std::uint8_t* p, const std::array<float, 3>& c) {
  for (int k = 0; k < 3; ++k)
    if (std::abs(p[k] - 255.0f * c[k]) > 2.0f) return false;
  return true;
}
}  // namespace

TEST_CASE("heatmap_legend: the bar runs through the colour map; labels at readable sizes", "[app]") {
  render::Image img = grey(512, 512);
  const render::LegendPlacement p = render::drawHeatmapLegend(img, 0.5f, "mm", "|o - o_dense|");
  REQUIRE(p.text);
  REQUIRE(p.boxY1 <= 512);
  REQUIRE(p.boxY0 > 400);  // along the bottom edge
  const int y = (p.barY0 + p.barY1) / 2;
  REQUIRE(near(px(img, p.barX0, y), render::colormap(0.0f)));
  REQUIRE(near(px(img, p.barX1 - 1, y), render::colormap(1.0f)));
  const int mid = (p.barX0 + p.barX1) / 2;
  REQUIRE((near(px(img, mid, y), render::colormap(0.5f)) || near(px(img, mid - 1, y), render::colormap(0.5f))));
  int light = 0;  // label text (near-white) between the bar and the box's bottom
  for (int yy = p.barY1; yy < p.boxY1; ++yy)
    for (int x = p.boxX0; x < p.boxX1; ++x) light += px(img, x, yy)[0] > 200;
  REQUIRE(light > 20);
  REQUIRE(px(img, 256, 100)[0] == 128);  // the face above is untouched
  REQUIRE(render::legendNumber(0.125f) == "0.125");
  REQUIRE(render::legendNumber(1.2e-5f) == "1.2e-05");

  render::Image small = grey(64, 32);
  REQUIRE_FALSE(render::drawHeatmapLegend(small, 1.0f, "mm", "e").text);  // the bar alone
  REQUIRE_THROWS_WITH(render::drawHeatmapLegend(img, std::nanf(""), "mm", "e"), Catch::Contains("max: expected a finite"));
  render::Image tiny = grey(8, 8);
  REQUIRE_THROWS_WITH(render::drawHeatmapLegend(tiny, 1.0f, "mm", "e"), Catch::Contains("at least 16 x 16"));
}

TEST_CASE("heatmap_legend: the window and the PNG share one painter; a window canvas shows the PNG's pixels",
          "[app]") {
  // what the window's ImGui canvas receives, replayed onto an image, is the PNG legend pixel for pixel
  struct Recording final : render::LegendCanvas {
    struct Rect {
      int x0, y0, x1, y1;
      std::array<std::uint8_t, 3> rgb;
      float alpha;
    };
    std::vector<Rect> rects;
    void fillRect(int x0, int y0, int x1, int y1, std::array<std::uint8_t, 3> rgb, float alpha) override {
      rects.push_back({x0, y0, x1, y1, rgb, alpha});
    }
  };
  const int w = 234, h = 64;  // the window's legend: its content width, a 64-row canvas
  Recording rec;
  const render::LegendPlacement painted = render::paintHeatmapLegend(rec, w, h, 0.5f, "mm", "|o - o_dense|");
  REQUIRE(painted.text);
  REQUIRE(rec.rects.size() > 50);  // box, bar columns, glyph quads
  render::Image png = grey(w, h);
  const render::LegendPlacement drawn = render::drawHeatmapLegend(png, 0.5f, "mm", "|o - o_dense|");
  CHECK(drawn.boxY0 == painted.boxY0);
  render::Image replay = grey(w, h);
  for (const auto& r : rec.rects)
    for (int y = std::max(r.y0, 0); y < std::min(r.y1, h); ++y)
      for (int x = std::max(r.x0, 0); x < std::min(r.x1, w); ++x) {
        std::uint8_t* p = &replay.pixels[(static_cast<std::size_t>(y) * w + x) * 4];
        for (int k = 0; k < 3; ++k)
          p[k] = static_cast<std::uint8_t>(std::lround(r.alpha * r.rgb[k] + (1 - r.alpha) * p[k]));
        p[3] = 255;
      }
  CHECK(replay.pixels == png.pixels);
  // the rows a window reserves hold the whole box, and no rectangle lies outside the canvas
  const int rows = render::heatmapLegendRows(w);
  CHECK(painted.boxY0 >= h - rows);
  CHECK(painted.boxY1 <= h);
  for (const auto& r : rec.rects) {
    CHECK(r.x0 >= 0);
    CHECK(r.x1 <= w);
    CHECK(r.y0 >= h - rows);
  }
  REQUIRE_THROWS_WITH(render::paintHeatmapLegend(rec, 10, 64, 0.5f, "mm", "e"), Catch::Contains("at least 16 x 16"));
}
