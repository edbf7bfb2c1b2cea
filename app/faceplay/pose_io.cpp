// pose_io.cpp — pose JSON through nlohmann-json.
#include "app/faceplay/pose_io.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "core/bounded_read.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/json_guard.h"
#include "core/text.h"

namespace fplay::app {

std::string poseJson(const core::Rig& rig, const Eigen::VectorXf& x) {
  if (x.size() != rig.nControls())
    throw InvalidInput("poseJson: x: expected " + std::to_string(rig.nControls()) + " controls, got " +
                       std::to_string(x.size()));
  nlohmann::ordered_json j;
  j["version"] = kPoseVersion;
  j["rig"] = rig.name;
  nlohmann::ordered_json c = nlohmann::ordered_json::object();
  for (int i = 0; i < rig.nControls(); ++i) c[rig.rules.controls[i]] = x[i];
  j["controls"] = c;
  return j.dump(2) + "\n";
}

void savePose(const std::string& path, const core::Rig& rig, const Eigen::VectorXf& x) {
  core::writeFileAtomic(path, poseJson(rig, x));
}

LoadedPose parsePose(const std::string& text, const std::string& where, const core::Rig& rig) {
  // depth, 32-bit integers, float range (json_guard.h) before parsing
  nlohmann::json j = core::parseCheckedJson(text, where, "pose file");
  if (!j.is_object()) throw FileError(where + ": expected a JSON object, got " + std::string(j.type_name()));
  if (!j.contains("version") || !j["version"].is_number_integer())
    throw FileError(where + ": \"version\": expected the integer " + std::to_string(kPoseVersion) + ", got " +
                    (j.contains("version") ? j["version"].dump() : std::string("nothing")));
  if (j["version"].get<int>() != kPoseVersion)
    throw FileError(where + ": \"version\": expected " + std::to_string(kPoseVersion) + ", got " + j["version"].dump());
  if (!j.contains("controls") || !j["controls"].is_object())
    throw FileError(where + ": \"controls\": expected an object of name: value, got " +
                    (j.contains("controls") ? std::string(j["controls"].type_name()) : std::string("nothing")));
  LoadedPose p;
  p.x = Eigen::VectorXf::Zero(rig.nControls());
  if (j.contains("rig") && j["rig"].is_string()) p.rigName = j["rig"].get<std::string>();
  for (const auto& [name, value] : j["controls"].items()) {
    const double v = value.is_number() ? value.get<double>() : 0.0;
    const bool finite = value.is_number() && std::isfinite(v);
    if (!finite || std::abs(v) > core::kMaxControlMagnitude) {
      const auto at = core::jsonValuePosition(text, {"controls", name});
      throw FileError(where + ": " + (at ? core::lineColumn(*at) + ": " : std::string()) + "control \"" + name +
                      "\": expected a finite number" +
                      (finite ? " in [-" + core::describe(core::kMaxControlMagnitude) + ", " +
                                    core::describe(core::kMaxControlMagnitude) + "]"
                              : std::string()) +
                      ", got " + value.dump());
    }
    const int c = rig.controlIndex(name);
    if (c < 0)
      p.unknown.push_back(name);
    else
      p.x[c] = value.get<float>();
  }
  return p;
}

LoadedPose loadPose(const std::string& path, const core::Rig& rig) {
  return parsePose(core::readFileText(path), path, rig);
}

}  // namespace fplay::app
