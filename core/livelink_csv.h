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
/// non-finite values, values beyond ±kMaxControlMagnitude (bounded_read.h), non-increasing times. Memory is reserved
/// for the rows the file can hold, never per header column alone.
Clip loadLiveLinkCsv(const std::string& path);

/// Same from text in memory; `where` names it in messages, `clipName` is the clip's name.
Clip parseLiveLinkCsv(const std::string& text, const std::string& where, const std::string& clipName);

}  // namespace fplay::core
