// pose_io_test.cpp — pose JSON round trip, unknown names reported, every validation path.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "app/faceplay/pose_io.h"
#include "app_test_rig.h"
#include "core/file_io.h"
#include "test_paths.h"

using namespace fplay;

TEST_CASE("pose_io: save then load gives the same controls", "[app]") {
  const core::Rig rig = test::tinyRig();
  Eigen::VectorXf x(4);
  x << 0.25f, 1.0f, 0.0f, 0.75f;
  const std::string path = test::tmpDir("pose_io") + "/p.json";
  app::savePose(path, rig, x);
  const app::LoadedPose p = app::loadPose(path, rig);
  REQUIRE(p.rigName == "tiny");
  REQUIRE(p.unknown.empty());
  REQUIRE(p.x.isApprox(x));
  const auto j = nlohmann::json::parse(core::readFileText(path));
  REQUIRE(j["version"] == 1);
  REQUIRE(j["controls"]["mouthSmile"].get<float>() == Approx(0.75f));
}

TEST_CASE("pose_io: unknown controls are returned, absent ones are 0", "[app]") {
  const core::Rig rig = test::tinyRig();
  const auto p = app::parsePose(R"({"version":1,"rig":"x","controls":{"jawOpen":0.5,"noSuch":1}})", "p.json", rig);
  REQUIRE(p.unknown == std::vector<std::string>{"noSuch"});
  REQUIRE(p.x[0] == Approx(0.5f));
  REQUIRE(p.x[1] == 0.0f);
}

TEST_CASE("pose_io: invalid files name the file and the problem", "[app]") {
  const core::Rig rig = test::tinyRig();
  REQUIRE_THROWS_WITH(app::parsePose("{", "p.json", rig), Catch::Contains("p.json: not a JSON pose file"));
  REQUIRE_THROWS_WITH(app::parsePose("[1]", "p.json", rig), Catch::Contains("expected a JSON object, got array"));
  REQUIRE_THROWS_WITH(app::parsePose(R"({"controls":{}})", "p.json", rig),
                      Catch::Contains("\"version\": expected the integer 1, got nothing"));
  REQUIRE_THROWS_WITH(app::parsePose(R"({"version":2,"controls":{}})", "p.json", rig),
                      Catch::Contains("\"version\": expected 1, got 2"));
  REQUIRE_THROWS_WITH(app::parsePose(R"({"version":1})", "p.json", rig),
                      Catch::Contains("\"controls\": expected an object of name: value, got nothing"));
  REQUIRE_THROWS_WITH(app::parsePose(R"({"version":1,"controls":{"jawOpen":"a"}})", "p.json", rig),
                      Catch::Contains("control \"jawOpen\": expected a finite number, got \"a\""));
  REQUIRE_THROWS_WITH(app::loadPose("/nonexistent/p.json", rig), Catch::Contains("/nonexistent/p.json"));
  REQUIRE_THROWS_WITH(app::poseJson(rig, Eigen::VectorXf::Zero(2)), Catch::Contains("expected 4 controls, got 2"));
}

TEST_CASE("pose_io: untrusted pose files: huge values, deep nesting and wide integers name file, line and column",
          "[app]") {
  const core::Rig rig = test::tinyRig();
  // 1e300 became inf as a float, and the later error named no file
  REQUIRE_THROWS_WITH(app::parsePose("{\"version\": 1,\n \"controls\": {\"jawOpen\": 1e300}}", "p.json", rig),
                      "p.json: line 2, column 26: number 1e300 is outside the float range (|x| <= 3.4028235e+38)");
  REQUIRE_THROWS_WITH(app::parsePose("{\"version\": 1,\n \"controls\": {\"jawOpen\": 5e4}}", "p.json", rig),
                      "p.json: line 2, column 26: control \"jawOpen\": expected a finite number in [-1000, 1000], "
                      "got 50000.0");
  REQUIRE_THROWS_WITH(app::parsePose(R"({"version": 4294967297, "controls": {}})", "p.json", rig),
                      "p.json: line 1, column 13: integer 4294967297 is outside the 32-bit range [-2147483648, "
                      "2147483647]");
  std::string deep = R"({"version": 1, "controls": {}, "x": )";
  for (int i = 0; i < 100000; ++i) deep += "[";
  REQUIRE_THROWS_WITH(app::parsePose(deep, "p.json", rig),
                      "p.json: line 1, column 100: JSON nested deeper than 64 levels (refused before parsing)");
}
