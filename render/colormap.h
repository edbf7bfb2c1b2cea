// colormap.h — the heatmap colour map (a polynomial fit of Google's "Turbo", Mikhailov 2019), shared by the shader
// (shaders/mesh_renderer.frag, same coefficients) and the ImGui legend so both show the same colours.
#pragma once
#include <algorithm>
#include <array>

namespace fplay::render {

/// RGB in [0,1] for t in [0,1] (clamped): Turbo over [0.15, 1], so 0 = bright blue (no error), 1 = dark red
/// (>= the legend maximum); Turbo's dark violet low end is skipped so zero-error skin stays readable.
inline std::array<float, 3> colormap(float t) {
  t = 0.15f + 0.85f * std::clamp(t, 0.0f, 1.0f);
  const float t2 = t * t, t3 = t2 * t, t4 = t2 * t2, t5 = t4 * t;
  auto poly = [&](float c0, float c1, float c2, float c3, float c4, float c5) {
    return std::clamp(c0 + c1 * t + c2 * t2 + c3 * t3 + c4 * t4 + c5 * t5, 0.0f, 1.0f);
  };
  return {poly(0.13572138f, 4.61539260f, -42.66032258f, 132.13108234f, -152.94239396f, 59.28637943f),
          poly(0.09140261f, 2.19418839f, 4.84296658f, -14.18503333f, 4.27729857f, 2.82956604f),
          poly(0.10667330f, 12.64194608f, -60.58204836f, 110.36276771f, -89.90310912f, 27.34824973f)};
}

}  // namespace fplay::render
