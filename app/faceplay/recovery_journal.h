// recovery_journal.h — the player's crash journal: after every edit the window writes the user's unsaved work
// (PlayerSession::Work: controls, timeline clips with their keys, interpolation and tangents, length, rate, offset
// layer and joint tracks, the active clip, the playhead) to a recovery file, atomically (core::writeFileAtomic: temp + fsync + rename), so a crash or SIGKILL
// loses at most the edit being made. The next start finds the file and offers to restore it (for the same rig);
// the file goes away when the work is saved, discarded at the quit question, or refused at that offer.
//   file: {"version": 1, "rig": "<name>", "rigPath": "<path or empty>", "time": t, "active": i,
//          "poseEdited": b, "clipsEdited": b, "controls": {"<control>": v, ...},
//          "clips": [{"name", "fps", "length", "dense", "interpolation": "LINEAR"|"STEP"|"CUBICSPLINE",
//                     "times": [...], "values": [[one row per key, in control order]],
//                     ("inTangents", "outTangents": rows like "values", CUBICSPLINE only),
//                     "layer": [{"time", "easeFrames", "delta": [...]}],
//                     ("joints": [{"node": "<skeleton node name>", "path": "rotation"|"translation"|"scale",
//                                  "interpolation", "times", "values", ("inTangents", "outTangents")}]: the
//                                  clip's joint tracks, when it has any)}]}
// Default place: $XDG_STATE_HOME/faceplay/recovery.json, else ~/.local/state/faceplay/recovery.json
// (`faceplay --recovery-file PATH` overrides; scripted runs journal only when given one).
// Cost: one JSON write of the whole work per edit (a dense 60 s capture of 53 controls at 60 fps is ~2 MB).
#pragma once
#include <cstdint>
#include <optional>
#include <string>

#include "app/faceplay/player_session.h"

namespace fplay::app {

constexpr int kRecoveryVersion = 1;

struct RecoveredWork {
  std::string rigName, rigPath;
  PlayerSession::Work work;
};

/// The journal text of the session's work.
std::string recoveryJson(const PlayerSession& session);
/// Parses a journal for `rig` (the rig the session has open). Throws FileError naming `where` and the field for
/// a malformed file, one written for another rig (name or control count), or values that are not finite.
RecoveredWork parseRecovery(const std::string& text, const std::string& where, const core::Rig& rig);

class RecoveryJournal {
 public:
  RecoveryJournal() = default;  ///< off
  explicit RecoveryJournal(std::string path) : path_(std::move(path)) {}
  /// $XDG_STATE_HOME/faceplay/recovery.json, else $HOME/.local/state/faceplay/recovery.json ("" without either).
  static std::string defaultPath();

  const std::string& path() const { return path_; }
  bool on() const { return !path_.empty(); }
  /// Once per frame: writes the journal when the session changed since the last write and has unsaved work;
  /// removes it when nothing is unsaved. Does nothing while paused (a restore offer is on screen) or off.
  /// Returns true when it wrote. Throws FileError when the file cannot be written.
  bool update(const PlayerSession& session);
  /// The journal a previous run left for the session's rig: none when there is no file; throws FileError for a
  /// file that cannot be used (the caller reports it and may discard()).
  std::optional<RecoveredWork> pending(const PlayerSession& session) const;
  void discard();  ///< removes the file (and forgets what was written)
  bool paused = false;

 private:
  std::string path_;
  std::optional<std::uint64_t> written_;  ///< changeCount of the last write
};

}  // namespace fplay::app
