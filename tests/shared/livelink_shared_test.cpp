// livelink_shared_test.cpp — every Live Link Face capture in ../shared parses; times match the timecode text;
// the ARKit coefficients bind to ICT-FaceKit's control names (taken from the OBJ file names, not the importer).
#include <catch2/catch.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/clip_binding.h"
#include "core/livelink_csv.h"
#include "test_paths.h"

using namespace fplay;
namespace fs = std::filesystem;

namespace {
std::vector<std::string> csvFiles() {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(test::livelinkDir()))
    if (e.path().extension() == ".csv") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::string> lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  std::string l;
  while (std::getline(in, l))
    if (!l.empty()) out.push_back(l);
  return out;
}

/// Independent reading of a 60 fps timecode "HH:MM:SS:FF.mmm" → seconds.
double timecodeSeconds(const std::string& row) {
  int hh = 0, mm = 0, ss = 0, ff = 0, milli = 0;
  REQUIRE(std::sscanf(row.c_str(), "%d:%d:%d:%d.%d", &hh, &mm, &ss, &ff, &milli) == 5);
  return hh * 3600.0 + mm * 60.0 + ss + (ff + milli / 1000.0) / 60.0;
}

std::vector<float> rowValues(const std::string& row) {
  std::vector<float> v;
  std::stringstream s(row);
  std::string cell;
  int col = 0;
  while (std::getline(s, cell, ','))
    if (col++ >= 2) v.push_back(std::stof(cell));
  return v;
}

/// ICT control names: every *.obj of FaceXModel except the neutral and the identity modes.
std::vector<std::string> ictControlNames() {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(test::ictModelDir())) {
    if (e.path().extension() != ".obj") continue;
    const std::string stem = e.path().stem().string();
    if (stem == "generic_neutral_mesh" || stem.rfind("identity", 0) == 0) continue;
    out.push_back(stem);
  }
  std::sort(out.begin(), out.end());
  return out;
}
}  // namespace

TEST_CASE("livelink_shared: every row of every capture parses and times match the timecodes", "[shared]") {
  const auto files = csvFiles();
  REQUIRE(files.size() >= 7);
  for (const std::string& f : files) {
    CAPTURE(f);
    const core::Clip clip = core::loadLiveLinkCsv(f);
    REQUIRE_NOTHROW(clip.validate(f));
    const auto text = lines(f);
    REQUIRE(clip.nKeys() == static_cast<int>(text.size()) - 1);
    REQUIRE(clip.nKeys() > 1000);
    REQUIRE(clip.nChannels() == 61);
    CHECK(clip.channels.front() == "EyeBlinkLeft");
    CHECK(clip.channels[51] == "TongueOut");
    CHECK(clip.channels.back() == "RightEyeRoll");
    const double t0 = timecodeSeconds(text[1]);
    CHECK(clip.times.front() == 0.0);
    CHECK(clip.times.back() == Approx(timecodeSeconds(text.back()) - t0).margin(1e-9));
    const int mid = clip.nKeys() / 2;
    CHECK(clip.times[mid] == Approx(timecodeSeconds(text[mid + 1]) - t0).margin(1e-9));
    // ~60 Hz throughout.
    for (int k = 1; k < clip.nKeys(); ++k) {
      const double dt = clip.times[k] - clip.times[k - 1];
      if (dt < 0.016 || dt > 0.0175) FAIL("row " << k + 1 << ": dt " << dt);
    }
    for (int row : {1, mid + 1, static_cast<int>(text.size()) - 1}) {
      const auto v = rowValues(text[row]);
      REQUIRE(v.size() == 61);
      for (int c = 0; c < 61; ++c) REQUIRE(clip.values(row - 1, c) == v[c]);
    }
  }
}

TEST_CASE("livelink_shared: ARKit coefficients bind to ICT-FaceKit controls", "[shared]") {
  const auto controls = ictControlNames();
  REQUIRE(controls.size() >= 53);
  core::RigRules rules;
  rules.controls = controls;
  const core::Clip clip = core::loadLiveLinkCsv(csvFiles().front());
  const core::ClipBinding b = core::bindClip(clip, rules);
  auto controlsOf = [&](const std::string& channel) {
    const auto it = std::find(clip.channels.begin(), clip.channels.end(), channel);
    REQUIRE(it != clip.channels.end());
    std::vector<std::string> names;
    for (int c : b.controlsOfChannel[it - clip.channels.begin()]) names.push_back(controls[c]);
    return names;
  };
  // The 52 ARKit coefficients: all but TongueOut (ICT has no tongue shape) map.
  int mapped = 0;
  for (int ch = 0; ch < 52; ++ch) {
    CAPTURE(clip.channels[ch]);
    if (clip.channels[ch] == "TongueOut") {
      CHECK(b.controlsOfChannel[ch].empty());
      continue;
    }
    CHECK(!b.controlsOfChannel[ch].empty());
    mapped += b.controlsOfChannel[ch].empty() ? 0 : 1;
  }
  CHECK(mapped == 51);
  CHECK(controlsOf("EyeBlinkLeft") == std::vector<std::string>{"eyeBlink_L"});
  CHECK(controlsOf("MouthSmileRight") == std::vector<std::string>{"mouthSmile_R"});
  CHECK(controlsOf("JawOpen") == std::vector<std::string>{"jawOpen"});
  CHECK(controlsOf("MouthRollLower") == std::vector<std::string>{"mouthRollLower"});
  CHECK(controlsOf("BrowInnerUp") == std::vector<std::string>{"browInnerUp_L", "browInnerUp_R"});
  CHECK(controlsOf("CheekPuff") == std::vector<std::string>{"cheekPuff_L", "cheekPuff_R"});
  // Head and eye rotations, and TongueOut, are reported, never silently dropped.
  std::vector<std::string> expectUnmapped = {"TongueOut", "HeadYaw", "HeadPitch", "HeadRoll", "LeftEyeYaw",
                                             "LeftEyePitch", "LeftEyeRoll", "RightEyeYaw", "RightEyePitch", "RightEyeRoll"};
  CHECK(b.unmapped == expectUnmapped);
  // ICT controls ARKit does not drive.
  CHECK(std::find(b.undriven.begin(), b.undriven.end(), "cheekRaiser_L") != b.undriven.end());
  CHECK(std::find(b.undriven.begin(), b.undriven.end(), "eyeBlink_L") == b.undriven.end());
}
