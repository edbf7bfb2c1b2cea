// export_driver.cpp — the player's export in its own process (killed_export_test.cpp kills it with SIGKILL while
// it writes). Opens RIG in a PlayerSession, keys three poses (control 0 at 0.25, 0.75, 0.5) at 0, 1 and 2 s on a
// new clip, then exports it REPEATS times to OUT — `clip`: the clip alone (PlayerSession::exportClipOnly,
// .glb / .gltf / .csv), `rig`: the rig with the clip (PlayerSession::exportClip) — every time the same bytes.
//   fplay_export_driver clip|rig RIG OUT REPEATS
#include <cstdio>
#include <exception>
#include <string>

#include "app/faceplay/player_session.h"

int main(int argc, char** argv) {
  using namespace fplay;
  if (argc != 5) {
    std::fprintf(stderr, "usage: %s clip|rig RIG OUT REPEATS\n", argv[0]);
    return 2;
  }
  try {
    const std::string mode = argv[1], out = argv[3];
    app::PlayerSession s;
    s.openRig(argv[2]);
    s.newClip("take", 2.0, 30.0);
    const float values[3] = {0.25f, 0.75f, 0.5f};
    for (int k = 0; k < 3; ++k) {
      s.seek(k);
      s.setControl(0, values[k]);
      s.keyCurrentPose();
    }
    const int repeats = std::stoi(argv[4]);
    for (int i = 0; i < repeats; ++i) {
      if (mode == "rig")
        s.exportClip(out);
      else
        s.exportClipOnly(out);
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fplay_export_driver: %s\n", e.what());
    return 1;
  }
}
