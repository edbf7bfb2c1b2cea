// livelink_csv_test.cpp — Live Link Face CSV parsing on small files written by the test (every malformed case)
// (livelink_csv.h; binding the channels to a rig is clip_binding_test.cpp).
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/file_io.h"
#include "core/livelink_csv.h"
#include "test_paths.h"

using namespace fplay;

namespace {
const char* kHeader = "Timecode,BlendshapeCount,EyeBlinkLeft,JawOpen,BrowInnerUp,HeadYaw\n";

std::string writeCsv(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name;
  core::writeFileAtomic(path, text);
  return path;
}
}  // namespace

TEST_CASE("livelink_csv: parses timecodes at the capture rate and values per channel", "[core]") {
  const std::string dir = test::tmpDir("livelink_ok");
  // 60 fps (a second boundary occurs, largest FF is 59): t = SS + (FF + .mmm) / 60.
  const std::string path = writeCsv(dir, "take.csv",
                                    std::string(kHeader) +
                                        "10:00:00:59.000,4,0.1,0.2,0.3,0.05\r\n"
                                        "10:00:01:00.000,4,0.2,0.4,0.6,-0.1\r\n"
                                        "\n"
                                        "10:00:01:01.500,4,1.0,0.0,0.25,0.0\r\n");
  const core::Clip clip = core::loadLiveLinkCsv(path);
  REQUIRE_NOTHROW(clip.validate("take.csv"));
  CHECK(clip.name == "take");
  CHECK(clip.interpolation == core::Interpolation::Linear);
  REQUIRE(clip.channels == std::vector<std::string>{"EyeBlinkLeft", "JawOpen", "BrowInnerUp", "HeadYaw"});
  REQUIRE(clip.nKeys() == 3);
  CHECK(clip.times[0] == 0.0);
  CHECK(clip.times[1] == Approx(1.0 / 60.0));
  CHECK(clip.times[2] == Approx(2.5 / 60.0));
  CHECK(clip.values(0, 0) == 0.1f);
  CHECK(clip.values(1, 2) == 0.6f);
  CHECK(clip.values(1, 3) == -0.1f);
  CHECK(clip.values(2, 0) == 1.0f);
  CHECK(clip.sample(0.5 / 60.0)[1] == Approx(0.3f));
}

TEST_CASE("livelink_csv: a capture within one second defaults to 60 fps; 30 fps is detected", "[core]") {
  const std::string dir = test::tmpDir("livelink_rate");
  const core::Clip a = core::loadLiveLinkCsv(writeCsv(dir, "a.csv", std::string(kHeader) +
                                                                        "01:02:03:10.000,4,0,0,0,0\n"
                                                                        "01:02:03:12.000,4,0,0,0,0\n"));
  CHECK(a.times[1] == Approx(2.0 / 60.0));
  const core::Clip b = core::loadLiveLinkCsv(writeCsv(dir, "b.csv", std::string(kHeader) +
                                                                        "01:02:03:28.000,4,0,0,0,0\n"
                                                                        "01:02:03:29.000,4,0,0,0,0\n"
                                                                        "01:02:04:00.000,4,0,0,0,0\n"));
  CHECK(b.times[1] == Approx(1.0 / 30.0));
  CHECK(b.times[2] == Approx(2.0 / 30.0));
  // Across an hour boundary.
  const core::Clip c = core::loadLiveLinkCsv(writeCsv(dir, "c.csv", std::string(kHeader) +
                                                                        "00:59:59:59.000,4,0,0,0,0\n"
                                                                        "01:00:00:00.000,4,0,0,0,0\n"));
  CHECK(c.times[1] == Approx(1.0 / 60.0));
}

TEST_CASE("livelink_csv: malformed files name the file, line, column and value", "[core]") {
  const std::string dir = test::tmpDir("livelink_bad");
  const std::string ok = "10:00:00:01.000,4,0.1,0.2,0.3,0.0\n";
  auto load = [&](const std::string& name, const std::string& text) {
    return core::loadLiveLinkCsv(writeCsv(dir, name, text));
  };
  REQUIRE_THROWS_AS(load("cols.csv", std::string(kHeader) + ok + "10:00:00:02.000,4,0.1,0.2,0.3\n"), FileError);
  REQUIRE_THROWS_WITH(load("cols.csv", std::string(kHeader) + ok + "10:00:00:02.000,4,0.1,0.2,0.3\n"),
                      Catch::Contains("cols.csv") && Catch::Contains("line 3") && Catch::Contains("expected 6 columns") &&
                          Catch::Contains("got 5"));
  REQUIRE_THROWS_WITH(load("num.csv", std::string(kHeader) + ok + "10:00:00:02.000,4,0.1,abc,0.3,0\n"),
                      Catch::Contains("num.csv: line 3, column 4 (JawOpen)") && Catch::Contains("expected a number") &&
                          Catch::Contains("'abc'"));
  REQUIRE_THROWS_WITH(load("empty_cell.csv", std::string(kHeader) + "10:00:00:02.000,4,0.1,,0.3,0\n"),
                      Catch::Contains("line 2, column 4 (JawOpen)") && Catch::Contains("got ''"));
  REQUIRE_THROWS_WITH(load("trail.csv", std::string(kHeader) + "10:00:00:02.000,4,0.1,0.5x,0.3,0\n"),
                      Catch::Contains("'0.5x'"));
  REQUIRE_THROWS_WITH(load("nan.csv", std::string(kHeader) + ok + "10:00:00:02.000,4,0.1,0.2,nan,0\n"),
                      Catch::Contains("line 3, column 5 (BrowInnerUp)") && Catch::Contains("finite") &&
                          Catch::Contains("'nan'"));
  REQUIRE_THROWS_WITH(load("inf.csv", std::string(kHeader) + "10:00:00:02.000,4,inf,0.2,0.1,0\n"),
                      Catch::Contains("column 3 (EyeBlinkLeft)") && Catch::Contains("'inf'"));
  REQUIRE_THROWS_WITH(load("tc.csv", std::string(kHeader) + ok + "10:00:xx:02.000,4,0.1,0.2,0.3,0\n"),
                      Catch::Contains("tc.csv: line 3, column 1 (Timecode)") && Catch::Contains("HH:MM:SS:FF.mmm") &&
                          Catch::Contains("'10:00:xx:02.000'"));
  REQUIRE_THROWS_WITH(load("tc2.csv", std::string(kHeader) + "10:00:02.000,4,0.1,0.2,0.3,0\n"),
                      Catch::Contains("line 2, column 1 (Timecode)"));
  REQUIRE_THROWS_WITH(load("tc3.csv", std::string(kHeader) + "10:61:00:02.000,4,0.1,0.2,0.3,0\n"),
                      Catch::Contains("'10:61:00:02.000'"));
  REQUIRE_THROWS_WITH(load("order.csv", std::string(kHeader) + ok + "10:00:00:01.000,4,0.1,0.2,0.3,0\n"),
                      Catch::Contains("order.csv: line 3, column 1 (Timecode)") && Catch::Contains("strictly increasing"));
  REQUIRE_THROWS_WITH(load("count.csv", std::string(kHeader) + "10:00:00:01.000,5,0.1,0.2,0.3,0\n"),
                      Catch::Contains("line 2, column 2 (BlendshapeCount)") && Catch::Contains("expected 4") &&
                          Catch::Contains("got 5"));
  REQUIRE_THROWS_WITH(load("count2.csv", std::string(kHeader) + "10:00:00:01.000,x,0.1,0.2,0.3,0\n"),
                      Catch::Contains("column 2 (BlendshapeCount)") && Catch::Contains("'x'"));
  REQUIRE_THROWS_WITH(load("header.csv", "Time,Count,EyeBlinkLeft\n" + ok),
                      Catch::Contains("header.csv: line 1") && Catch::Contains("expected header columns"));
  REQUIRE_THROWS_WITH(load("header2.csv", "Timecode,BlendshapeCount\n"), Catch::Contains("expected header columns"));
  REQUIRE_THROWS_WITH(load("dup.csv", "Timecode,BlendshapeCount,JawOpen,JawOpen\n"),
                      Catch::Contains("line 1, column 4") && Catch::Contains("duplicate 'JawOpen'"));
  REQUIRE_THROWS_WITH(load("blankname.csv", "Timecode,BlendshapeCount,JawOpen,\n"),
                      Catch::Contains("column 4") && Catch::Contains("empty header cell"));
  REQUIRE_THROWS_WITH(load("norows.csv", std::string(kHeader)), Catch::Contains("norows.csv") && Catch::Contains("data row"));
  REQUIRE_THROWS_WITH(load("empty.csv", ""), Catch::Contains("empty.csv") && Catch::Contains("empty file"));
  REQUIRE_THROWS_WITH(core::loadLiveLinkCsv(dir + "/missing.csv"), Catch::Contains("missing.csv") && Catch::Contains("cannot open"));
}

TEST_CASE("livelink_csv: a control clip written as Live Link CSV reads back at its rate and values", "[core]") {
  core::RigRules rules;
  rules.controls = {"jawOpen", "eyeBlink_L", "browInnerUp_L", "browInnerUp_R", "tongueTwist"};
  core::Clip c;
  c.name = "take";
  c.channels = rules.controls;
  c.times = {0.0, 1.0, 2.0};
  c.values.resize(3, 5);
  c.values << 0.0f, 0.1f, 0.2f, 0.2f, 0.9f,  //
      0.5f, 0.3f, 0.4f, 0.4f, 0.9f,           //
      1.0f, 0.5f, 0.6f, 0.6f, 0.9f;
  std::vector<std::string> unexported;
  const core::Clip ll = core::toLiveLinkClip(c, rules, &unexported);
  REQUIRE(ll.channels == core::liveLinkChannels());
  REQUIRE(ll.channels.size() == 61);
  REQUIRE(unexported == std::vector<std::string>{"browInnerUp_R", "tongueTwist"});  // BrowInnerUp reads _L
  const std::string dir = test::tmpDir("livelink_write");
  for (double fps : {30.0, 60.0}) {
    CAPTURE(fps);
    const std::string path = dir + "/take" + std::to_string(static_cast<int>(fps)) + ".csv";
    core::saveLiveLinkCsv(ll, fps, 2.5, path);
    const core::Clip back = core::loadLiveLinkCsv(path);
    REQUIRE(back.nKeys() == static_cast<int>(2.5 * fps) + 1);
    REQUIRE(back.times.back() == Approx(2.5).margin(1e-9));
    REQUIRE(back.times[1] == Approx(1.0 / fps).margin(1e-9));
    const auto col = [&](const char* name) {
      return static_cast<int>(std::find(back.channels.begin(), back.channels.end(), name) - back.channels.begin());
    };
    REQUIRE(back.sample(0.5)[col("JawOpen")] == Approx(0.25f).margin(1e-6));
    REQUIRE(back.sample(2.0)[col("EyeBlinkLeft")] == Approx(0.5f).margin(1e-6));
    REQUIRE(back.sample(1.0)[col("BrowInnerUp")] == Approx(0.4f).margin(1e-6));
    REQUIRE(back.sample(2.4)[col("JawOpen")] == Approx(1.0f).margin(1e-6));  // held after the last key
    REQUIRE(back.sample(1.0)[col("CheekPuff")] == 0.0f);                   // no control behind it
  }
  REQUIRE_THROWS_WITH(core::liveLinkCsvText(ll, 29.97, 1.0), Catch::Contains("fps: expected one of 24, 25, 30"));
  REQUIRE_THROWS_WITH(core::liveLinkCsvText(ll, 30.0, -1.0), Catch::Contains("length: expected a finite number"));
  core::Clip bad = c;
  bad.channels[4] = "nothere";
  REQUIRE_THROWS_WITH(core::toLiveLinkClip(bad, rules, nullptr), Catch::Contains("nothere"));
}

TEST_CASE("livelink_csv: files as the apps write them: a UTF-8 BOM, CRLF, BlendShapeCount in another case",
          "[core]") {
  const std::string dir = test::tmpDir("livelink_apps");
  const std::string rows = "10:00:00:00.000,2,0.25,0.5\r\n10:00:00:01.000,2,0.75,1\r\n";
  for (const char* header : {"\xEF\xBB\xBFTimecode,BlendShapeCount,EyeBlinkLeft,JawOpen\r\n",
                             "timecode,BLENDSHAPECOUNT,EyeBlinkLeft,JawOpen\r\n"}) {
    CAPTURE(header);
    const core::Clip clip = core::loadLiveLinkCsv(writeCsv(dir, "app.csv", std::string(header) + rows));
    REQUIRE(clip.channels == std::vector<std::string>{"EyeBlinkLeft", "JawOpen"});
    REQUIRE(clip.nKeys() == 2);
    CHECK(clip.values(0, 0) == 0.25f);
    CHECK(clip.values(1, 1) == 1.0f);
  }
  SECTION("an error shows the invisible characters of the header") {
    const std::string path = writeCsv(dir, "bad.csv", "\xEF\xBB\xBF\xEF\xBB\xBFTime\tcode,BlendShapeCount,A\r\n" + rows);
    REQUIRE_THROWS_WITH(core::loadLiveLinkCsv(path),
                        path + ": line 1: expected header columns 'Timecode,BlendshapeCount,<coefficients...>' (any "
                               "letter case), got '<BOM>Time\\tcode,BlendShapeCount,A\\r'");
  }
}

TEST_CASE("livelink_csv: values far outside [0, 1] and huge headers are refused where they are read", "[core]") {
  const std::string dir = test::tmpDir("livelink_untrusted");
  const std::string path = writeCsv(dir, "big.csv", std::string(kHeader) + "10:00:00:02.000,4,0.1,1e30,0.3,0\n");
  REQUIRE_THROWS_WITH(core::loadLiveLinkCsv(path),
                      path + ": line 2, column 4 (JawOpen): expected a value in [-1000, 1000] (coefficients are in "
                             "[0, 1]), got '1e30'");
  // 10^6 header columns reserve for the rows the file can hold, not 8 KB each (8 GB before)
  std::string header = "Timecode,BlendshapeCount";
  for (int c = 0; c < 1000000; ++c) header += ",c" + std::to_string(c);
  REQUIRE_THROWS_WITH(core::parseLiveLinkCsv(header + "\n", "wide.csv", "wide"),
                      "wide.csv: expected at least one data row after the header, got none");
  const core::Clip clip = core::parseLiveLinkCsv(std::string(kHeader) + "10:00:00:02.000,4,0.1,0.2,0.3,-0.5\n",
                                                 "mem.csv", "mem");
  REQUIRE(clip.name == "mem");
  REQUIRE(clip.values(0, 3) == -0.5f);
}

TEST_CASE("livelink_csv: one list of frame rates, for isLiveLinkRate and its messages", "[core]") {
  REQUIRE(core::liveLinkRateList() == "24, 25, 30, 48, 50, 60, 120, 240");
  for (const double r : core::kLiveLinkRates) REQUIRE(core::isLiveLinkRate(r));
  for (const double r : {0.0, 23.976, 29.97, 59.94, 100.0}) REQUIRE_FALSE(core::isLiveLinkRate(r));
}
