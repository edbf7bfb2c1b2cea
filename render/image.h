// image.h — RGBA8 images for screenshots, headless renders and golden-image tests: PNG encode/decode (stb) and
// a tolerant comparison. Pure CPU: no GL, usable from tests.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace fplay::render {

/// width x height RGBA8, row 0 at the TOP (PNG order). pixels.size() == 4·width·height.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;
};

/// Throws InvalidInput("<where>: size: expected > 0 x > 0, got 0x5") unless width and height are positive.
void checkImageSize(int width, int height, const std::string& where);
/// A width x height image of zero bytes (checkImageSize first).
Image blankImage(int width, int height, const std::string& where);

/// Flips rows in place (GL's glReadPixels returns row 0 at the bottom). O(w·h).
void flipVertical(Image& image);

/// PNG bytes of the image (stb_image_write, RGBA). Throws InvalidInput when the size does not match the pixels.
std::vector<std::uint8_t> encodePng(const Image& image);

/// Writes the PNG atomically (core::writeFileAtomic). Throws FileError naming the path.
void savePng(const Image& image, const std::string& path);

/// Reads a PNG (any channel count → RGBA). Throws FileError("<path>: not a PNG image: <reason>").
Image loadPng(const std::string& path);

/// Difference of two same-size images: mean |a-b| over all RGB channels (0..255) and the fraction of pixels whose
/// max channel difference exceeds `threshold`. Throws InvalidInput when the sizes differ ("expected WxH, got WxH").
struct ImageDiff {
  double meanAbs = 0.0;         ///< 0..255
  double fractionDiffering = 0; ///< 0..1
};
ImageDiff compareImages(const Image& a, const Image& b, int threshold = 16);

}  // namespace fplay::render
