// review_test_fixture.h — the rig and blobs of the review tests (review_session, review_view, review_screen,
// review_script, review_window): demo-small as a .glb plus two hss-banded blobs at τ 1e-2 and 1e-4 and one plain
// hss blob, made once per test process.
#pragma once
#include <memory>
#include <string>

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
    x.dir = tmpDir("review_session_fixture");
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

}  // namespace fplay::test
