// material_test_rig.h — a rig with three materials for the material tests (tests/core, tests/cli, tests/app): three
// unit quads side by side in the z = 0 plane, x in [0, 1] red, [1, 2] green, [2, 3] textured with a 2 x 1 PNG
// (left texel blue, right texel yellow, NEAREST, CLAMP_TO_EDGE), each quad its own triangle range; one target
// "lift" raises the textured quad by 0.5 in z. pngBytes writes the PNG (stored deflate, no library), so the test
// knows the exact bytes and pixels.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/rig.h"
#include "core/rig_rules.h"

namespace fplay::test {

inline std::uint32_t pngCrc(const std::uint8_t* p, std::size_t n, std::uint32_t c = 0xFFFFFFFFu) {
  for (std::size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return c;
}

/// An 8-bit RGBA PNG of width x height (rgba: rows top first), zlib "stored" blocks (one row fits one block).
inline std::vector<std::uint8_t> pngBytes(int width, int height, const std::vector<std::uint8_t>& rgba) {
  std::vector<std::uint8_t> raw;  // filter byte 0 + the row
  for (int y = 0; y < height; ++y) {
    raw.push_back(0);
    raw.insert(raw.end(), rgba.begin() + y * width * 4, rgba.begin() + (y + 1) * width * 4);
  }
  std::vector<std::uint8_t> z = {0x78, 0x01};
  const std::size_t n = raw.size();  // one final stored block (n < 65536 here)
  z.insert(z.end(), {1, static_cast<std::uint8_t>(n & 0xFF), static_cast<std::uint8_t>(n >> 8),
                     static_cast<std::uint8_t>(~n & 0xFF), static_cast<std::uint8_t>((~n >> 8) & 0xFF)});
  z.insert(z.end(), raw.begin(), raw.end());
  std::uint32_t a = 1, b = 0;
  for (const std::uint8_t v : raw) a = (a + v) % 65521, b = (b + a) % 65521;
  const std::uint32_t adler = (b << 16) | a;
  for (int s = 24; s >= 0; s -= 8) z.push_back(static_cast<std::uint8_t>(adler >> s));
  std::vector<std::uint8_t> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  auto chunk = [&](const char* type, const std::vector<std::uint8_t>& data) {
    for (int s = 24; s >= 0; s -= 8) out.push_back(static_cast<std::uint8_t>(data.size() >> s));
    const std::size_t at = out.size();
    out.insert(out.end(), type, type + 4);
    out.insert(out.end(), data.begin(), data.end());
    const std::uint32_t crc = ~pngCrc(out.data() + at, out.size() - at);
    for (int s = 24; s >= 0; s -= 8) out.push_back(static_cast<std::uint8_t>(crc >> s));
  };
  std::vector<std::uint8_t> ihdr;
  for (const int v : {width, height})
    for (int s = 24; s >= 0; s -= 8) ihdr.push_back(static_cast<std::uint8_t>(v >> s));
  ihdr.insert(ihdr.end(), {8, 6, 0, 0, 0});  // 8 bits, RGBA, deflate, adaptive filtering, no interlace
  chunk("IHDR", ihdr);
  chunk("IDAT", z);
  chunk("IEND", {});
  return out;
}

/// The texture of the textured quad: 2 x 1, blue then yellow.
inline core::Texture materialTestTexture() {
  core::Texture t;
  t.name = "checker";
  t.mimeType = "image/png";
  t.width = 2;
  t.height = 1;
  t.rgba = {0, 0, 255, 255, 255, 255, 0, 255};
  t.encoded = pngBytes(t.width, t.height, t.rgba);
  t.wrapS = t.wrapT = 33071;           // CLAMP_TO_EDGE
  t.magFilter = t.minFilter = 9728;    // NEAREST
  return t;
}

inline core::Rig makeMaterialTestRig() {
  core::Rig rig;
  rig.name = "materials";
  const int Q = 3;
  rig.n.resize(4 * Q, 3);
  rig.uv.resize(4 * Q, 2);
  rig.triangles.resize(2 * Q, 3);
  for (int q = 0; q < Q; ++q) {
    const float x0 = static_cast<float>(q);
    rig.n.row(4 * q + 0) << x0, 0, 0;
    rig.n.row(4 * q + 1) << x0 + 1, 0, 0;
    rig.n.row(4 * q + 2) << x0 + 1, 1, 0;
    rig.n.row(4 * q + 3) << x0, 1, 0;
    rig.uv.row(4 * q + 0) << 0, 1;
    rig.uv.row(4 * q + 1) << 1, 1;
    rig.uv.row(4 * q + 2) << 1, 0;
    rig.uv.row(4 * q + 3) << 0, 0;
    rig.triangles.row(2 * q) << 4 * q, 4 * q + 1, 4 * q + 2;
    rig.triangles.row(2 * q + 1) << 4 * q, 4 * q + 2, 4 * q + 3;
  }
  rig.B = Eigen::MatrixXf::Zero(3 * 4 * Q, 1);
  for (int v = 8; v < 12; ++v) rig.B(3 * v + 2, 0) = 0.5f;
  rig.targetNames = {"lift"};
  rig.rules = core::allPrimaryRules(rig.targetNames);
  core::Material red, green, textured;
  red.name = "red";
  red.baseColor << 1, 0, 0, 1;
  green.name = "green";
  green.baseColor << 0, 1, 0, 1;
  green.doubleSided = true;
  textured.name = "textured";
  textured.baseColorTexture = 0;
  textured.alphaMode = "MASK";
  textured.alphaCutoff = 0.25f;
  rig.surface.materials = {red, green, textured};
  rig.surface.ranges = {{0, 2, 0}, {2, 2, 1}, {4, 2, 2}};
  rig.surface.textures = {materialTestTexture()};
  return rig;
}

}  // namespace fplay::test
