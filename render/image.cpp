// image.cpp — PNG I/O through stb_image / stb_image_write, and the golden-image comparison.
#include "render/image.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>

#include "core/error.h"
#include "core/file_io.h"

#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wsign-compare"
#endif
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#include <stb_image_write.h>
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_STATIC
#define STBI_ONLY_PNG
#include <stb_image.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

namespace fplay::render {

namespace {
void checkSize(const Image& image, const char* where) {
  if (image.width <= 0 || image.height <= 0 ||
      image.pixels.size() != static_cast<std::size_t>(image.width) * image.height * 4)
    throw InvalidInput(std::string(where) + ": image: expected 4*" + std::to_string(image.width) + "*" +
                       std::to_string(image.height) + " bytes, got " + std::to_string(image.pixels.size()));
}
void appendBytes(void* context, void* data, int size) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(context);
  const auto* p = static_cast<const std::uint8_t*>(data);
  out->insert(out->end(), p, p + size);
}
}  // namespace

void checkImageSize(int width, int height, const std::string& where) {
  if (width <= 0 || height <= 0)
    throw InvalidInput(where + ": size: expected > 0 x > 0, got " + std::to_string(width) + "x" +
                       std::to_string(height));
}

Image blankImage(int width, int height, const std::string& where) {
  checkImageSize(width, height, where);
  Image img;
  img.width = width;
  img.height = height;
  img.pixels.assign(static_cast<std::size_t>(width) * height * 4, 0);
  return img;
}

void flipVertical(Image& image) {
  const std::size_t row = static_cast<std::size_t>(image.width) * 4;
  for (int y = 0; y < image.height / 2; ++y)
    std::swap_ranges(image.pixels.begin() + y * row, image.pixels.begin() + (y + 1) * row,
                     image.pixels.begin() + (image.height - 1 - y) * row);
}

std::vector<std::uint8_t> encodePng(const Image& image) {
  checkSize(image, "encodePng");
  std::vector<std::uint8_t> out;
  if (!stbi_write_png_to_func(appendBytes, &out, image.width, image.height, 4, image.pixels.data(), image.width * 4))
    throw InvalidInput("encodePng: stb_image_write failed for a " + std::to_string(image.width) + "x" +
                       std::to_string(image.height) + " image");
  return out;
}

void savePng(const Image& image, const std::string& path) { core::writeFileAtomic(path, encodePng(image)); }

Image loadPng(const std::string& path) {
  const std::vector<std::uint8_t> bytes = core::readFileBytes(path);
  int w = 0, h = 0, n = 0;
  stbi_uc* data = stbi_load_from_memory(bytes.data(), static_cast<int>(bytes.size()), &w, &h, &n, 4);
  if (!data) throw FileError(path + ": not a PNG image: " + stbi_failure_reason());
  Image img;
  img.width = w;
  img.height = h;
  img.pixels.assign(data, data + static_cast<std::size_t>(w) * h * 4);
  stbi_image_free(data);
  return img;
}

ImageDiff compareImages(const Image& a, const Image& b, int threshold) {
  checkSize(a, "compareImages");
  checkSize(b, "compareImages");
  if (a.width != b.width || a.height != b.height)
    throw InvalidInput("compareImages: size: expected " + std::to_string(a.width) + "x" + std::to_string(a.height) +
                       ", got " + std::to_string(b.width) + "x" + std::to_string(b.height));
  const std::size_t n = static_cast<std::size_t>(a.width) * a.height;
  double sum = 0.0;
  std::size_t differing = 0;
  for (std::size_t i = 0; i < n; ++i) {
    int maxd = 0;
    for (int c = 0; c < 3; ++c) {
      const int d = std::abs(int(a.pixels[4 * i + c]) - int(b.pixels[4 * i + c]));
      sum += d;
      maxd = std::max(maxd, d);
    }
    if (maxd > threshold) ++differing;
  }
  return {sum / (3.0 * n), double(differing) / double(n)};
}

}  // namespace fplay::render
