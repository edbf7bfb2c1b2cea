// test_grid_mesh.h — an n x n vertex grid over [0,1]^2 with a gentle bump (z = 0.1 sin 3x cos 2y), two triangles
// per cell: the small mesh that rig-generator and CLI tests put targets on.
#pragma once
#include <cmath>

#include "core/rig.h"

namespace fplay::test {

/// Sets rig.n (n² x 3) and rig.triangles (2(n-1)² x 3). n >= 2.
inline void fillGridMesh(core::Rig& rig, int n) {
  rig.n.resize(n * n, 3);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const float x = static_cast<float>(i) / (n - 1), y = static_cast<float>(j) / (n - 1);
      rig.n.row(i * n + j) << x, y, 0.1f * std::sin(3.0f * x) * std::cos(2.0f * y);
    }
  rig.triangles.resize(2 * (n - 1) * (n - 1), 3);
  int t = 0;
  for (int i = 0; i + 1 < n; ++i)
    for (int j = 0; j + 1 < n; ++j) {
      const int a = i * n + j, b = a + n, c = a + 1, d = b + 1;
      rig.triangles.row(t++) << a, b, d;
      rig.triangles.row(t++) << a, d, c;
    }
}

}  // namespace fplay::test
