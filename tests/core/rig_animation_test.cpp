// rig_animation_test.cpp — rig_animation.h: animation files bound to a rig. A skinned glb written by FacePlay's
// own writer gives back its skeletal clip as the same tracks (node, path, interpolation, times, values) bound to the
// rig's skin by node name; weights and joint tracks of one animation stay one animation; a Live Link CSV's head yaw
// becomes a rotation track of a head skin; channels that drive nothing are listed, and a clip that drives nothing at
// all is an error naming the file, the clip and its channels.
#include <catch2/catch.hpp>
#include <filesystem>

#include "core/error.h"
#include "core/file_io.h"
#include "core/gltf_io.h"
#include "core/rig_animation.h"
#include "gltf_corpus.h"

using namespace fplay;
using Catch::Contains;

namespace {

std::string scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "fplay_rig_animation_test";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

/// makeSkinnedTestRig without its weight clips: one animation, "turn", joints only.
core::Rig skeletalOnlyRig() {
  core::Rig rig = test::makeSkinnedTestRig();
  rig.clips.clear();
  return rig;
}

}  // namespace

TEST_CASE("rig_animation: a skinned glb's skeletal clip comes back as the same tracks, bound by node name", "[core]") {
  const core::Rig rig = skeletalOnlyRig();
  const std::string path = scratch("skel.glb");
  core::saveGltf(rig, path);
  const std::vector<core::RigAnimation> a = core::loadRigAnimations(path, rig);
  REQUIRE(a.size() == 1);
  REQUIRE(a[0].name() == "turn");
  REQUIRE(a[0].controls.nKeys() == 0);  // joints only
  REQUIRE(a[0].unmapped.empty());
  REQUIRE(a[0].endTime() == 1.0);
  const core::SkeletalClip& got = a[0].skeletal;
  const core::SkeletalClip& want = rig.skeletalClips[0];
  REQUIRE(got.tracks.size() == want.tracks.size());
  for (std::size_t i = 0; i < want.tracks.size(); ++i) {
    CAPTURE(i);
    const core::NodeTrack& g = got.tracks[i];
    const core::NodeTrack& w = want.tracks[i];
    REQUIRE(g.node == w.node);  // the rig's skin node of the same name
    REQUIRE(g.path == w.path);
    REQUIRE(g.keys.interpolation == w.keys.interpolation);
    REQUIRE(g.keys.times.size() == w.keys.times.size());
    for (std::size_t k = 0; k < w.keys.times.size(); ++k) REQUIRE(float(g.keys.times[k]) == float(w.keys.times[k]));
    REQUIRE(g.keys.values == w.keys.values);
  }
  // the rig read back from the same file has the same tracks too (the writer's round trip)
  const core::Rig back = core::loadGltf(path);
  REQUIRE(back.skeletalClips.at(0).tracks.size() == want.tracks.size());
  for (std::size_t i = 0; i < want.tracks.size(); ++i) REQUIRE(back.skeletalClips[0].tracks[i].keys.values == want.tracks[i].keys.values);
}

TEST_CASE("rig_animation: weights and joint tracks of one animation stay one clip", "[core]") {
  core::Rig rig = skeletalOnlyRig();
  core::Clip smile;
  smile.name = "turn";  // the skeletal clip's name: one glTF animation with weights and TRS channels
  smile.channels = {"smile"};
  smile.times = {0.0, 2.0};
  smile.values.resize(2, 1);
  smile.values << 0.0f, 1.0f;
  rig.clips = {smile};
  const std::string path = scratch("both.glb");
  core::saveGltf(rig, path);
  const auto a = core::loadRigAnimations(path, rig);
  REQUIRE(a.size() == 1);
  REQUIRE(a[0].controls.nKeys() == 2);
  REQUIRE(a[0].skeletal.tracks.size() == 2);
  REQUIRE(a[0].endTime() == 2.0);  // the later of the two parts
}

TEST_CASE("rig_animation: joint tracks on nodes the rig lacks are unmapped; a clip driving nothing is refused",
          "[core]") {
  const core::Rig skinned = skeletalOnlyRig();
  const std::string path = scratch("skel2.glb");
  core::saveGltf(skinned, path);
  SECTION("another rig without a skeleton: nothing to drive") {
    const core::Rig plain = test::makeIoTestRig();
    REQUIRE_THROWS_WITH(core::loadRigAnimations(path, plain),
                        Contains(path + ": no clip channel drives a control of rig \"io-test\"") &&
                            Contains("clip \"turn\", channels: head rotation, neck translation"));
  }
  SECTION("a skeleton with only one of the nodes") {
    core::Rig half = skinned;
    half.skin.nodes[2].name = "skull";
    const auto a = core::loadRigAnimations(path, half);
    REQUIRE(a[0].skeletal.tracks.size() == 1);
    REQUIRE(a[0].unmapped == std::vector<std::string>{"head rotation"});
  }
  SECTION("a Live Link CSV whose channels name nothing") {
    const std::string csv = scratch("none.csv");
    core::writeFileAtomic(csv, "Timecode,BlendshapeCount,TongueOut,HeadYaw\n10:00:00:00.000,2,0.5,0.1\n");
    REQUIRE_THROWS_WITH(core::loadRigAnimations(csv, test::makeIoTestRig()),
                        Contains(csv + ": no clip channel drives a control of rig") &&
                            Contains("channels: TongueOut, HeadYaw"));
  }
}

TEST_CASE("rig_animation: Live Link head yaw drives a rig's head joint; the rest of its channels are listed",
          "[core]") {
  core::Rig rig = test::makeSkinnedTestRig();  // its joints: neck, head
  const std::string csv = scratch("take.csv");
  core::writeFileAtomic(csv,
                        "Timecode,BlendshapeCount,Smile,HeadYaw,LeftEyeYaw\n10:00:00:00.000,3,0.5,0.1,0.2\n"
                        "10:00:00:01.000,3,0.7,0.3,0.2\n");
  const auto a = core::loadRigAnimations(csv, rig);
  REQUIRE(a.size() == 1);
  REQUIRE(a[0].controls.nKeys() == 2);
  REQUIRE(a[0].skeletal.tracks.size() == 1);
  REQUIRE(a[0].skeletal.tracks[0].node == rig.skin.nodeIndex("head"));
  REQUIRE(a[0].unmapped == std::vector<std::string>{"LeftEyeYaw"});  // no eye joint
  const core::SkinPose p = core::sampleSkinPose(rig.skin, a[0].skeletal, a[0].endTime());
  const Eigen::Quaternionf expect = rig.skin.nodes[2].rest.r * Eigen::Quaternionf(Eigen::AngleAxisf(0.3f, Eigen::Vector3f::UnitY()));
  REQUIRE(p[2].r.angularDistance(expect) < 1e-5f);
}
