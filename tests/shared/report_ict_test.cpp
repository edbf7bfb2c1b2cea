// report_ict_test.cpp — facepack report on ICT-FaceKit (centimetres): lengths are reported in millimetres, i.e.
// the page's max vertex error is ten times the table's mesh-unit figure. Renders off (tests/app covers them).
#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include "core/file_io.h"
#include "test_paths.h"

using namespace fplay;

namespace {
int facepack(const std::string& args, const std::string& log) {
  const std::string cmd = std::string("\"") + FPLAY_FACEPACK_EXE + "\" " + args + " > \"" + log + "\" 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}
}  // namespace

TEST_CASE("report_ict: ICT-FaceKit errors are reported in millimetres", "[shared]") {
  const std::string dir = test::tmpDir("report_ict");
  const std::string rig = "\"" + test::ictModelDir() + "\"";
  REQUIRE(facepack("compress " + rig + " -o " + dir + "/ict.hss -q", dir + "/c.txt") == 0);
  REQUIRE(facepack("report " + rig + " " + dir + "/ict.hss -o " + dir + "/report --no-renders --only dense --runs 1 "
                   "--clip-frames 1 --random-poses 4 -q",
                   dir + "/r.txt") == 0);
  const std::string page = core::readFileText(dir + "/report/index.html");
  REQUIRE(page.find("Lengths in mm (ICT-FaceKit is in cm)") != std::string::npos);
  const nlohmann::json t = nlohmann::json::parse(core::readFileText(dir + "/report/table.json"));
  REQUIRE(t["rig"] == "ICT-FaceKit");
  const double cm = t["representations"].back()["max_vertex_error"].get<double>();
  REQUIRE(cm > 0);
  char mm[32];
  std::snprintf(mm, sizeof mm, "%.3e", 10.0 * cm);
  REQUIRE(page.find(std::string("<td>") + mm + "</td>") != std::string::npos);
}
