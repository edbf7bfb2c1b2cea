// image_test.cpp — PNG encode/decode round trip, vertical flip, and the golden comparison metric.
#include <catch2/catch.hpp>

#include "render/image.h"
#include "test_paths.h"

using namespace fplay;

namespace {
render::Image gradient(int w, int h) {
  render::Image img{w, h, std::vector<std::uint8_t>(std::size_t(w) * h * 4)};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = &img.pixels[(std::size_t(y) * w + x) * 4];
      p[0] = std::uint8_t(x * 255 / (w - 1));
      p[1] = std::uint8_t(y * 255 / (h - 1));
      p[2] = 77;
      p[3] = 255;
    }
  return img;
}
}  // namespace

TEST_CASE("image: PNG round trip is lossless", "[app]") {
  const render::Image a = gradient(17, 9);
  const std::string path = test::tmpDir("image") + "/g.png";
  render::savePng(a, path);
  const render::Image b = render::loadPng(path);
  REQUIRE(b.width == 17);
  REQUIRE(b.height == 9);
  REQUIRE(b.pixels == a.pixels);
  const auto d = render::compareImages(a, b);
  REQUIRE(d.meanAbs == 0.0);
  REQUIRE(d.fractionDiffering == 0.0);
}

TEST_CASE("image: flip and difference metrics", "[app]") {
  render::Image a = gradient(8, 4);
  render::Image b = a;
  render::flipVertical(b);
  REQUIRE(b.pixels[1] == a.pixels[(3 * 8) * 4 + 1]);  // row 0 green = old row 3 green
  render::flipVertical(b);
  REQUIRE(b.pixels == a.pixels);
  b.pixels[0] = std::uint8_t(a.pixels[0] + 100);  // one pixel, one channel, +100
  const auto d = render::compareImages(a, b, 16);
  REQUIRE(d.meanAbs == Approx(100.0 / (3 * 32)));
  REQUIRE(d.fractionDiffering == Approx(1.0 / 32));
}

TEST_CASE("image: bad sizes and files are rejected", "[app]") {
  const render::Image a = gradient(8, 4), b = gradient(4, 8);
  REQUIRE_THROWS_WITH(render::compareImages(a, b), Catch::Contains("size: expected 8x4, got 4x8"));
  render::Image bad{3, 3, std::vector<std::uint8_t>(5)};
  REQUIRE_THROWS_WITH(render::encodePng(bad), Catch::Contains("encodePng: image: expected 4*3*3 bytes, got 5"));
  const std::string path = test::tmpDir("image_bad") + "/not.png";
  {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    std::fputs("hello", f);
    std::fclose(f);
  }
  REQUIRE_THROWS_WITH(render::loadPng(path), Catch::Contains(path + ": not a PNG image"));
}
