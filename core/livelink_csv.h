// livelink_csv.h — Live Link Face CSV captures (Epic's iPhone app) → Clip, and a rig's clip → Live Link Face CSV
// (the player's "Export clip as Live Link CSV"). Binding its channels (ARKit names) to a rig's controls is
// clip_binding.h's.
// Layout: header `Timecode,BlendshapeCount,EyeBlinkLeft,...(52 ARKit names)...,HeadYaw,HeadPitch,HeadRoll,
// LeftEyeYaw,...`; rows `HH:MM:SS:FF.mmm,<count>,<values>`. Time of a row = its Timecode's wall-clock seconds
// relative to the first row (HH:MM:SS plus the .mmm fraction; FF is the frame number at the capture rate).
// Precisely (livelink_csv.cpp, docs/rig-model.md): t = 3600·HH + 60·MM + SS + (FF + 0.mmm) / rate — .mmm is the
// sub-frame fraction of FF (reading it as milliseconds is not monotonic on real captures); rate from the FF range.
#pragma once
#include <string>
#include <vector>

#include "core/clip.h"
#include "core/rig_rules.h"

namespace fplay::core {

/// Parses a Live Link Face CSV into a Linear clip whose channels are the CSV's coefficient names (PascalCase,
/// head/eye rotation channels included). Throws FileError naming the path, the line number, the column and the
/// value for: missing header columns, a row with the wrong number of columns, unparsable numbers or timecodes,
/// non-finite values, values beyond ±kMaxControlMagnitude (bounded_read.h), non-increasing times; invisible
/// characters in the quoted value are shown (\r, \t, <BOM>, \xNN). Memory is reserved for the rows the file can
/// hold, never per header column alone. Accepted as the apps write them: a UTF-8 byte-order mark, CRLF line ends, the header names Timecode and
/// BlendshapeCount in any letter case (BlendShapeCount).
Clip loadLiveLinkCsv(const std::string& path);

/// Same from text in memory; `where` names it in messages, `clipName` is the clip's name.
Clip parseLiveLinkCsv(const std::string& text, const std::string& where, const std::string& clipName);

// [SECTION] writing
/// Live Link Face's 61 coefficient columns in the app's order: the 52 ARKit blendshapes (EyeBlinkLeft ...
/// TongueOut), then HeadYaw, HeadPitch, HeadRoll, LeftEyeYaw ... RightEyeRoll.
const std::vector<std::string>& liveLinkChannels();

/// A control clip of `rules` (channels name its controls, clip_binding.h) as a clip over liveLinkChannels(): each
/// column holds the value of the first control that the channel binds to (bindClip's name matching: JawOpen →
/// jawOpen, EyeBlinkLeft → eyeBlink_L, BrowInnerUp → browInnerUp_L of a split pair), 0 where none does. Same times
/// and interpolation (CUBICSPLINE tangents carried the same way). `unexported` (may be null) receives the clip's
/// channels that no Live Link column reads, so they are reported, never dropped silently. Throws InvalidInput for a
/// channel naming no control of `rules`.
Clip toLiveLinkClip(const Clip& controlClip, const RigRules& rules, std::vector<std::string>* unexported);

/// The frame rates a Live Link CSV can be written at: the reader infers the rate from the frame numbers. The one
/// list of frame rates: the timeline's new clips and frame-rate menu offer these (app/faceplay/clip_edit.h).
inline constexpr double kLiveLinkRates[] = {24, 25, 30, 48, 50, 60, 120, 240};
bool isLiveLinkRate(double fps);
/// kLiveLinkRates for messages: "24, 25, 30, 48, 50, 60, 120, 240".
std::string liveLinkRateList();

/// CSV text of `clip` (channels = column names) sampled at every frame of [0, length] at `fps`: row i holds
/// clip.sample(i / fps), floor(length·fps + 1e-6) + 1 rows. Timecodes HH:MM:SS:FF.000 start at 00:00:00:<fps−1>, so
/// the second boundary after the first row lets loadLiveLinkCsv infer `fps` again (it reads rows at i / fps).
/// Values are written with 10 decimals, as the app does. Throws InvalidInput for an fps isLiveLinkRate rejects, a
/// length < 0 or not finite, or a clip without keys.
std::string liveLinkCsvText(const Clip& clip, double fps, double length);
/// Writes liveLinkCsvText atomically (core::writeFileAtomic).
void saveLiveLinkCsv(const Clip& clip, double fps, double length, const std::string& path);

}  // namespace fplay::core
