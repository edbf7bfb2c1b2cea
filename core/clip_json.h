// clip_json.h — an animation clip authored as text: one keyframe track per rig control, merged into one Clip.
//
//   {"version": 1, "name": "default",
//    "tracks": {"eyeBlink_L": [[0.0, 0], [0.1, 1], [0.2, 0]], "jawOpen": [[1.0, 0], [1.5, 0.8], [2.2, 0]]}}
//
// Each track is [time in seconds, value] pairs with strictly increasing times; between its keys a track is
// linear, before its first key it holds the first value, after its last the last (clip.h's sampling). The Clip
// has one channel per track (tracks in the JSON object's key order, which nlohmann-json sorts by name), LINEAR
// interpolation, and the keys at the sorted union of all tracks' times: each channel's value at a union time is
// its track's linear interpolation there, so sampling the Clip at any t gives every track's value exactly (the
// union holds every breakpoint). Channels are control names; binding them to a rig is clip_binding.h's job.
// Cost: O(K·C) for K union times and C tracks.
// Errors (InvalidInput naming the file, the track and the key): not an object, unknown version, no tracks, a
// track that is not an array of [t, v] pairs, non-finite numbers, times not strictly increasing.
#pragma once
#include <string>

#include "core/clip.h"

namespace fplay::core {

/// Parses the text of a clip JSON (`where` names it in errors).
Clip parseClipJson(const std::string& text, const std::string& where);

/// Reads and parses a clip JSON file; the clip's name defaults to the file's stem.
Clip loadClipJson(const std::string& path);

}  // namespace fplay::core
