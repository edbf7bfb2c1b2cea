// app_test_rig.h — a tiny hand-made rig for player tests: a 3x3-vertex grid quad (8 triangles), four primaries
// (jawOpen, eyeBlink_L, eyeBlink_R, mouthSmile) each moving some vertices along z, one corrective
// (eyeBlink_L * eyeBlink_R), and a 3-key linear clip over jawOpen and eyeBlink_L. tinySession(): a PlayerSession on it.
#pragma once
#include "app/faceplay/player_session.h"
#include "core/rig.h"

namespace fplay::test {

inline core::Rig tinyRig() {
  core::Rig r;
  r.name = "tiny";
  r.n.resize(9, 3);
  for (int i = 0; i < 9; ++i) r.n.row(i) << float(i % 3), float(i / 3), 0.0f;
  r.triangles.resize(8, 3);
  int f = 0;
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 2; ++x) {
      const int a = y * 3 + x;
      r.triangles.row(f++) << a, a + 1, a + 4;
      r.triangles.row(f++) << a, a + 4, a + 3;
    }
  r.targetNames = {"jawOpen", "eyeBlink_L", "eyeBlink_R", "mouthSmile", "eyeBlink_L+eyeBlink_R"};
  r.B = Eigen::MatrixXf::Zero(27, 5);
  r.B(3 * 1 + 2, 0) = 1.0f;  // jawOpen lifts vertex 1
  r.B(3 * 0 + 2, 1) = 0.5f;  // eyeBlink_L: vertex 0
  r.B(3 * 2 + 2, 2) = 0.5f;  // eyeBlink_R: vertex 2
  r.B(3 * 4 + 2, 3) = 0.25f; // mouthSmile: centre
  r.B(3 * 4 + 0, 4) = 0.1f;  // corrective: centre x
  r.rules.controls = {"jawOpen", "eyeBlink_L", "eyeBlink_R", "mouthSmile"};
  r.rules.targets.resize(5);
  for (int j = 0; j < 4; ++j) {
    r.rules.targets[j].kind = core::TargetKind::Primary;
    r.rules.targets[j].control = j;
  }
  r.rules.targets[4].kind = core::TargetKind::Corrective;
  r.rules.targets[4].drivers = {1, 2};
  core::Clip c;
  c.name = "tinyClip";
  c.channels = {"jawOpen", "eyeBlink_L"};
  c.times = {0.0, 1.0, 2.0};
  c.values.resize(3, 2);
  c.values << 0.0f, 0.0f, 1.0f, 0.5f, 0.0f, 1.0f;
  r.clips.push_back(c);
  return r;
}

/// A player session on tinyRig().
inline app::PlayerSession tinySession() {
  app::PlayerSession s;
  s.openRig(tinyRig(), "tiny");
  return s;
}

}  // namespace fplay::test
