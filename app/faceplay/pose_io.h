// pose_io.h — pose files: the primary controls x of one rig as JSON
//   {"version": 1, "rig": "<rig name>", "controls": {"jawOpen": 0.5, "eyeBlink_L": 1.0, ...}}
// Saved with every control (written atomically, core::writeFileAtomic). On load, controls absent from the file are 0
// and names the rig does not know are returned in `unknown` (the app shows them; they are never silently dropped).
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/rig.h"

namespace fplay::app {

constexpr int kPoseVersion = 1;

/// The JSON text of a pose (keys in control order, values as floats).
std::string poseJson(const core::Rig& rig, const Eigen::VectorXf& x);

/// Writes poseJson atomically. Throws InvalidInput when x.size() != nControls, FileError on write failure.
void savePose(const std::string& path, const core::Rig& rig, const Eigen::VectorXf& x);

struct LoadedPose {
  Eigen::VectorXf x;                  ///< nControls values
  std::string rigName;                ///< the "rig" field (informational: a pose may be applied to another rig)
  std::vector<std::string> unknown;   ///< control names in the file that the rig lacks
};

/// Parses a pose file. Throws FileError naming the path and the problem: unreadable, not JSON, version missing or
/// not 1, "controls" missing or not an object, a value that is not a finite number (names the control).
LoadedPose loadPose(const std::string& path, const core::Rig& rig);
LoadedPose parsePose(const std::string& text, const std::string& where, const core::Rig& rig);

}  // namespace fplay::app
