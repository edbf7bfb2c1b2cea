// livelink_csv.h — Live Link Face CSV captures (Epic's iPhone app) → Clip, and binding clip channels to a rig.
// Layout: header `Timecode,BlendshapeCount,EyeBlinkLeft,...(52 ARKit names)...,HeadYaw,HeadPitch,HeadRoll,
// LeftEyeYaw,...`; rows `HH:MM:SS:FF.mmm,<count>,<values>`. Time of a row = its Timecode's wall-clock seconds
// relative to the first row (HH:MM:SS plus the .mmm fraction; FF is the frame number at the capture rate).
// Precisely (livelink_csv.cpp, docs/rig-model.md): t = 3600·HH + 60·MM + SS + (FF + 0.mmm) / rate — .mmm is the
// sub-frame fraction of FF (reading it as milliseconds is not monotonic on real captures); rate from the FF range.
#pragma once
#include <string>
#include <vector>

#include "core/clip.h"
#include "core/rig.h"

namespace fplay::core {

/// Parses a Live Link Face CSV into a Linear clip whose channels are the CSV's coefficient names (PascalCase,
/// head/eye rotation channels included). Throws FileError naming the path, the line number, the column and the
/// value for: missing header columns, a row with the wrong number of columns, unparsable numbers or timecodes,
/// non-finite values, non-increasing times.
Clip loadLiveLinkCsv(const std::string& path);

/// How clip channels drive rig controls. A channel may drive several controls (ICT splits browInnerUp and
/// cheekPuff into _L/_R); channels that drive nothing are listed in `unmapped`, never silently dropped.
struct ClipBinding {
  std::vector<std::vector<int>> controlsOfChannel;  ///< per clip channel: rig control indices it drives
  std::vector<std::string> unmapped;                ///< clip channel names that drive no control
  std::vector<std::string> undriven;                ///< rig controls no channel drives (informational)
};

/// Name matching: exact, then case-insensitive, then ARKit "…Left"/"…Right" ↔ "…_L"/"…_R", then a channel whose
/// control is split in two drives both "<name>_L" and "<name>_R". Head/eye rotation channels stay unmapped.
ClipBinding bindClip(const Clip& clip, const RigRules& rules);

/// Controls x at time t (nControls values; undriven controls are 0).
Eigen::VectorXf sampleControls(const Clip& clip, const ClipBinding& binding, int nControls, double t);

}  // namespace fplay::core
