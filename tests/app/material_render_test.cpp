// material_render_test.cpp — materials drawn, end to end: `faceplay --headless` on a .glb with three materials
// (tests/material_test_rig.h: red, green and a 2 x 1 blue | yellow texture, left to right) shows each colour, in that
// order from left to right, in one row; the same rig read back through the NullRenderer gets its surface (ranges,
// texture) through applyRigSurface; a bad surface is refused by the mesh naming it.
#include <catch2/catch.hpp>

#include "app_test_util.h"
#include "core/gltf_io.h"
#include "core/rig_io.h"
#include "material_test_rig.h"
#include "render/image.h"
#include "render/null_renderer.h"
#include "test_paths.h"

using namespace fplay;

namespace {

enum Hue { kRed, kGreen, kBlue, kYellow, kHues };

/// Which strong hue a pixel is, or -1: the dominant channels at least 1.6x the others (lighting scales all three).
int hueOf(const std::uint8_t* p) {
  const float r = p[0], g = p[1], b = p[2];
  if (r > 60 && r > 1.6f * g && r > 1.6f * b) return kRed;
  if (g > 60 && g > 1.6f * r && g > 1.6f * b) return kGreen;
  if (b > 60 && b > 1.6f * r && b > 1.6f * g) return kBlue;
  if (r > 60 && g > 60 && r > 1.6f * b && g > 1.6f * b && std::abs(r - g) < 0.25f * r) return kYellow;
  return -1;
}

}  // namespace

TEST_CASE("material_render: the headless player draws each material's base colour and the texture in place",
          "[app]") {
  const std::string dir = test::tmpDir("material_render");
  const std::string glb = dir + "/materials.glb";
  core::saveRig(test::makeMaterialTestRig(), glb);
  const std::string png = dir + "/materials.png";
  const int rc = test::runFaceplay("--headless \"" + glb + "\" --camera front -o \"" + png + "\" --size 192x96",
                                   dir + "/run.log");
  INFO(test::slurp(dir + "/run.log"));
  REQUIRE(rc == 0);
  const render::Image img = render::loadPng(png);
  double count[kHues] = {}, sumX[kHues] = {}, sumY[kHues] = {};
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const int h = hueOf(&img.pixels[4 * (static_cast<std::size_t>(y) * img.width + x)]);
      if (h < 0) continue;
      ++count[h];
      sumX[h] += x;
      sumY[h] += y;
    }
  double cx[kHues], cy[kHues];
  for (int h = 0; h < kHues; ++h) {
    CAPTURE(h, count[h]);
    // each quad covers about a fifth of the width: the texture's halves half that
    REQUIRE(count[h] > 0.01 * img.width * img.height);
    cx[h] = sumX[h] / count[h];
    cy[h] = sumY[h] / count[h];
  }
  CAPTURE(cx[kRed], cx[kGreen], cx[kBlue], cx[kYellow]);
  REQUIRE(cx[kRed] < cx[kGreen]);
  REQUIRE(cx[kGreen] < cx[kBlue]);  // the textured quad is right of green, its blue texel left of its yellow one
  REQUIRE(cx[kBlue] < cx[kYellow]);
  for (int h = 1; h < kHues; ++h) REQUIRE(std::abs(cy[h] - cy[kRed]) < 0.1 * img.height);  // one row
}

TEST_CASE("material_render: applyRigSurface gives the mesh the rig's ranges and texture; a bad one is refused",
          "[app]") {
  const core::Rig rig =
      core::loadGltfFromMemory(core::gltfBytes(test::makeMaterialTestRig(), true), true, "materials.glb");
  render::NullRenderer r;
  auto mesh = r.createMesh(rig.nVertices(), rig.triangles);
  render::applyRigSurface(*mesh, rig);
  const auto& nm = dynamic_cast<const render::NullMesh&>(*mesh);
  REQUIRE(nm.surface().ranges.size() == 3);
  REQUIRE(nm.surface().textures.size() == 1);
  REQUIRE(nm.surface().textures[0].rgba == test::materialTestTexture().rgba);
  core::Surface bad = rig.surface;
  bad.ranges[2].nTriangles = 5;
  REQUIRE_THROWS_WITH(mesh->setSurface(bad, rig.uv), Catch::Contains("material range 2"));
  REQUIRE_THROWS_WITH(mesh->setSurface(rig.surface, core::TexCoords(3, 2)), Catch::Contains("uv: expected 0 or 12"));
}
