// review_test_fixture.h — the rig and blobs of the review tests (review_session, review_view, review_screen,
// review_script, review_window): demo-small as a .glb plus two hss-banded blobs at τ 1e-2 and 1e-4 and one plain
// hss blob, made once per test process.
#pragma once
#include <unistd.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "app/faceplay/review_session.h"
#include "core/demo_rig.h"
#include "core/hss_blob.h"
#include "core/hss_build.h"
#include "core/rig_io.h"
#include "test_paths.h"

namespace fplay::test {

struct ReviewFixture {
  std::string dir, glb, coarse, fine, plain;
  std::shared_ptr<const core::Rig> rig;
};

inline const ReviewFixture& reviewFixture() {
  static const ReviewFixture f = [] {
    ReviewFixture x;
    x.dir = tmpDir("review_fixture_" + std::to_string(getpid()));  // CTest runs test files in parallel
    x.glb = x.dir + "/demo_small.glb";
    core::DemoRigOptions d;
    d.resolution = 0;
    core::saveRig(core::makeDemoRig(d), x.glb);
    x.rig = std::make_shared<const core::Rig>(core::loadRig(x.glb));
    auto blob = [&](const std::string& name, float tau, core::BandedMode m) {
      core::HssOptions o;
      o.tau = tau;
      o.banded = m;
      core::saveHssBlob(x.dir + "/" + name, core::buildHss(x.rig->B, o), o, core::fingerprint(*x.rig));
      return x.dir + "/" + name;
    };
    x.coarse = blob("coarse.hss", 1e-2f, core::BandedMode::All);
    x.fine = blob("fine.hss", 1e-4f, core::BandedMode::All);
    x.plain = blob("plain.hss", 1e-3f, core::BandedMode::None);
    return x;
  }();
  return f;
}

/// A review of dense (A) against the coarse blob (B) by "ann", into a new file `out`; mode unset: the default.
inline app::ReviewOptions reviewOptions(const std::string& out, std::uint64_t seed, int trials,
                                        std::optional<core::ReviewMode> mode = std::nullopt) {
  app::ReviewOptions o;
  o.a = "dense";
  o.b = reviewFixture().coarse;
  o.out = out;
  o.seed = seed;
  o.trials = trials;
  o.mode = mode;
  o.reviewer = "ann";
  o.rigPath = reviewFixture().glb;
  return o;
}

}  // namespace fplay::test
