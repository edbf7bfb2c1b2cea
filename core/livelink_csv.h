// livelink_csv.h — Live Link Face CSV captures (Epic's iPhone app) → Clip. Binding its channels (ARKit names) to a
// rig's controls is clip_binding.h's.
// Layout: header `Timecode,BlendshapeCount,EyeBlinkLeft,...(52 ARKit names)...,HeadYaw,HeadPitch,HeadRoll,
// LeftEyeYaw,...`; rows `HH:MM:SS:FF.mmm,<count>,<values>`. Time of a row = its Timecode's wall-clock seconds
// relative to the first row (HH:MM:SS plus the .mmm fraction; FF is the frame number at the capture rate).
// Precisely (livelink_csv.cpp, docs/rig-model.md): t = 3600·HH + 60·MM + SS + (FF + 0.mmm) / rate — .mmm is the
// sub-frame fraction of FF (reading it as milliseconds is not monotonic on real captures); rate from the FF range.
#pragma once
#include <string>
#include <vector>

#include "core/clip.h"

namespace fplay::core {

/// Parses a Live Link Face CSV into a Linear clip whose channels are the CSV's coefficient names (PascalCase,
/// head/eye rotation channels included). Throws FileError naming the path, the line number, the column and the
/// value for: missing header columns, a row with the wrong number of columns, unparsable numbers or timecodes,
/// non-finite values, non-increasing times; invisible characters in the quoted value are shown (\r, \t, <BOM>,
/// \xNN). Accepted as the apps write them: a UTF-8 byte-order mark, CRLF line ends, the header names Timecode and
/// BlendshapeCount in any letter case (BlendShapeCount).
Clip loadLiveLinkCsv(const std::string& path);

}  // namespace fplay::core
