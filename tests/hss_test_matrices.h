// hss_test_matrices.h — small deterministic blendshape-like matrices for the HSS tests (tests/core/hss_*_test.cpp):
// localized smooth targets on a grid-ordered "mesh", so the off-diagonal blocks are genuinely low rank.
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <random>

#include "core/hss_matrix.h"

namespace fplay::test {

/// 3V x T: target j is a smooth compactly supported bump (radius ~ `radius` of the unit square) at a random centre
/// with a random, slowly varying 3D direction. Vertex v sits at grid cell (v mod w, v div w), w = ceil(sqrt(V)).
inline Eigen::MatrixXf localizedTargets(int V, int T, unsigned seed, float radius = 0.35f) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f), u11(-1.0f, 1.0f);
  const int w = std::max(1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(V)))));
  Eigen::MatrixXf B = Eigen::MatrixXf::Zero(3 * V, T);
  for (int j = 0; j < T; ++j) {
    // centred on a random vertex, so every target moves at least that vertex
    const int cv = std::min(V - 1, static_cast<int>(u01(rng) * static_cast<float>(V)));
    const float cx = (static_cast<float>(cv % w) + 0.5f) / static_cast<float>(w);
    const float cy = (static_cast<float>(cv / w) + 0.5f) / static_cast<float>(w);
    const float r = radius * (0.5f + u01(rng));
    const float d[3] = {u11(rng), u11(rng), u11(rng)};
    const float fx = 3.0f * u11(rng), fy = 3.0f * u11(rng);
    for (int v = 0; v < V; ++v) {
      const float x = (static_cast<float>(v % w) + 0.5f) / static_cast<float>(w);
      const float y = (static_cast<float>(v / w) + 0.5f) / static_cast<float>(w);
      const float s = std::hypot(x - cx, y - cy) / r;
      if (s >= 1.0f) continue;
      const float bump = (1.0f - s * s) * (1.0f - s * s);
      for (int a = 0; a < 3; ++a) B(3 * v + a, j) = bump * (d[a] + 0.3f * std::sin(fx * x + fy * y + static_cast<float>(a)) + 0.05f);
    }
  }
  return B;
}

/// Seeded uniform [-1, 1] matrix.
inline Eigen::MatrixXf randomMatrix(int rows, int cols, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  Eigen::MatrixXf M(rows, cols);
  for (Eigen::Index j = 0; j < M.cols(); ++j)
    for (Eigen::Index i = 0; i < M.rows(); ++i) M(i, j) = u(rng);
  return M;
}

inline double relErr(const Eigen::MatrixXf& a, const Eigen::MatrixXf& b) {
  const double nb = b.cast<double>().norm();
  const double d = (a.cast<double>() - b.cast<double>()).norm();
  return nb > 0 ? d / nb : d;
}

}  // namespace fplay::test
