// io_test_rig.h — a small deterministic rig exercising every part of the glTF schema (all target kinds, jaw,
// identity, UVs, one clip per interpolation), shared by tests/core (gltf_io_test, rig_io_errors_test) and the
// facepack CLI tests (tests/cli, tests/shared).
#pragma once
#include <cmath>
#include <random>

#include "core/rig.h"

namespace fplay::test {

inline core::Rig makeIoTestRig() {
  core::Rig rig;
  rig.name = "io-test";
  const int nx = 6, ny = 5, V = nx * ny;
  rig.n.resize(V, 3);
  rig.uv.resize(V, 2);
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) {
      const int v = y * nx + x;
      rig.n.row(v) << 0.5f * x, 0.25f * y, 0.125f * std::sin(static_cast<float>(x + y));
      rig.uv.row(v) << x / 8.0f, y / 4.0f;
    }
  rig.triangles.resize(2 * (nx - 1) * (ny - 1), 3);
  int f = 0;
  for (int y = 0; y + 1 < ny; ++y)
    for (int x = 0; x + 1 < nx; ++x) {
      const int a = y * nx + x, b = a + 1, c = a + nx, d = c + 1;
      rig.triangles.row(f++) << a, b, d;
      rig.triangles.row(f++) << a, d, c;
    }
  std::mt19937 rng(1234);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  rig.targetNames = {"smile", "smile_half", "jawOpen", "smile_jawOpen"};
  rig.B = Eigen::MatrixXf::Zero(3 * V, 4);
  for (int j = 0; j < 4; ++j)
    for (int v = 0; v < V; ++v)
      if ((v + j) % 3 != 0)  // leave some vertices static so density < 1
        for (int c = 0; c < 3; ++c) rig.B(3 * v + c, j) = u(rng);
  rig.rules.controls = {"smile", "jawOpen"};
  rig.rules.targets.resize(4);
  rig.rules.targets[0] = {core::TargetKind::Primary, 0, 0.5f, {}};
  rig.rules.targets[1] = {core::TargetKind::InBetween, 0, 0.5f, {}};
  rig.rules.targets[2] = {core::TargetKind::Primary, 1, 0.5f, {}};
  rig.rules.targets[3] = {core::TargetKind::Corrective, -1, 0.5f, {0, 2}};
  rig.jaw.present = true;
  rig.jaw.pivot = Eigen::Vector3f(1.25f, -0.5f, -2.0f);
  rig.jaw.openAxis = Eigen::Vector3f(1, 0, 0);
  rig.jaw.sideAxis = Eigen::Vector3f(0, 1, 0);
  rig.jaw.forwardDir = Eigen::Vector3f(0, 0, 1);
  rig.jaw.openAngle = 0.3f;
  rig.jaw.openControl = 1;
  rig.jaw.skinWeights.resize(V);
  for (int v = 0; v < V; ++v) rig.jaw.skinWeights[v] = static_cast<float>(v % 7) / 6.0f;
  rig.jaw.fitRmsError = 0.125f;
  rig.jaw.fitMaxError = 0.75f;
  rig.identity.names = {"identity000", "identity001"};
  rig.identity.I.resize(3 * V, 2);
  for (int k = 0; k < 2; ++k)
    for (int i = 0; i < 3 * V; ++i) rig.identity.I(i, k) = u(rng);
  const core::Interpolation kinds[3] = {core::Interpolation::Linear, core::Interpolation::Step,
                                        core::Interpolation::CubicSpline};
  const char* names[3] = {"talk-linear", "blink-step", "smile-cubic"};
  for (int c = 0; c < 3; ++c) {
    core::Clip clip;
    clip.name = names[c];
    clip.interpolation = kinds[c];
    clip.channels = c == 1 ? std::vector<std::string>{"jawOpen"} : std::vector<std::string>{"smile", "jawOpen"};
    clip.times = {0.0, 0.5, 1.25, 2.0};
    const int C = clip.nChannels();
    clip.values.resize(4, C);
    for (int k = 0; k < 4; ++k)
      for (int ch = 0; ch < C; ++ch) clip.values(k, ch) = static_cast<float>((k * 3 + ch * 5 + c) % 8) / 8.0f;
    if (kinds[c] == core::Interpolation::CubicSpline) {
      clip.inTangents = Eigen::MatrixXf::Constant(4, C, 0.25f);
      clip.outTangents = Eigen::MatrixXf::Constant(4, C, -0.5f);
      clip.inTangents(1, 0) = 1.5f;
    }
    rig.clips.push_back(clip);
  }
  return rig;
}

}  // namespace fplay::test
