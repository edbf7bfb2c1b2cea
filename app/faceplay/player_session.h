// player_session.h — everything the player edits, without GL or ImGui (so tests drive it directly): the rig and its
// representations, the background HSS builds, the primary controls x, the symmetry lock, the clips and the playhead,
// undo/redo, pose files, clip import/export, and the startup policy (which pose a run starts on). The window
// (app_window.h), the panels and the headless renderer all work through this.
//
// Conventions: x has nControls() values; a clip in the session is a TimelineClip (clip_edit.h: a control clip with
// its length, frame rate and, for dense captures, an offset layer). When the playhead moves (play, scrub, frame step)
// x ← clip(t) + layer(t); slider edits then override x until the playhead moves again. The playhead moves over
// [0, length]; paused, it may also go past the end, and a key there extends the clip.
// Unsaved work: every edit (sliders, keys, clips) marks the pose or the clips as edited until they are saved
// (savePose, exportClip, exportClipOnly); unsaved() asks the window to confirm quitting. changeCount() counts every
// change, so the recovery journal (recovery_journal.h) knows when to write.
#pragma once
#include <Eigen/Core>
#include <memory>
#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "app/faceplay/app_options.h"
#include "app/faceplay/background_build.h"
#include "app/faceplay/playback.h"
#include "app/faceplay/representation_set.h"
#include "app/faceplay/undo_stack.h"
#include "core/rig.h"

namespace fplay::app {

class PlayerSession {
 public:
  PlayerSession() = default;
  /// Cancels the background builds and waits for their threads.
  ~PlayerSession();
  PlayerSession(PlayerSession&&) = default;
  PlayerSession& operator=(PlayerSession&&) = default;

  /// The demo rig (core::makeDemoRig) when path is empty, else core::loadRig(path); the blob is hssPath, or when
  /// empty "<rig stem>.hss" beside the rig if that exists. Throws FileError / InvalidInput: on failure the session
  /// is unchanged (the app keeps the current rig and shows the message).
  void openRig(const std::string& path, const std::string& hssPath = "", int demoResolution = 1);
  /// Opens a rig already in memory (validated; throws InvalidInput naming `label`). No blob.
  void openRig(core::Rig rig, const std::string& label);
  /// The demo resolution and blob path the current rig was opened with ("" / 1 for a rig given in memory).
  int demoResolution() const { return demoResolution_; }
  const std::string& blobPath() const { return blobPath_; }
  /// Loads a blob for the current rig (fingerprint checked). Throws FileError; the session is unchanged on failure.
  void attachBlob(const std::string& path);
  const core::Rig& rig() const { return *rig_; }
  std::shared_ptr<const core::Rig> rigPtr() const { return rig_; }
  const std::string& rigPath() const { return rigPath_; }
  RepresentationSet& representations() { return *reps_; }
  /// Current representation (dense after openRig); setRepresentation builds it if needed (a failed build keeps
  /// the current one).
  core::Representation representation() const { return representation_; }
  void setRepresentation(core::Representation r);

  // [SECTION] background HSS builds (background_build.h) — owned here: a dropped build (another rig opened, another
  // build started, cancelBuild) is cancelled and joined once it ends; the destructor cancels and joins them all.
  /// Starts building the HSS representation r for the current rig on a worker thread; the current representation
  /// stays. Nothing happens when that build is already running. InvalidInput for a non-HSS r.
  void startBuild(core::Representation r);
  /// The running (or finished, not yet installed) build for the current rig, or null.
  const BackgroundHssBuild* build() const { return build_.get(); }
  /// Once per frame: joins dropped builds that have ended; when the build is done, installs its matrix
  /// (RepresentationSet::adopt), switches to it and returns how long it took (seconds). Rethrows the build's error
  /// (the build is dropped either way). None while it runs or when there is no build.
  std::optional<double> pollBuild();
  /// Drops the running build: cancelled, it stops at its next safe point and is never installed.
  void cancelBuild();
  /// Cancels every build and waits for their threads (quitting); returns how many were still running.
  int stopBuilds();

  // [SECTION] controls
  const Eigen::VectorXf& controls() const { return x_; }
  /// Sets control c (mirrors to its _L/_R partner when the symmetry lock is on). Throws InvalidInput naming the
  /// control for an index out of range or a non-finite value. Does not record undo (see beginEdit). Marks the pose
  /// edited.
  void setControl(int c, float value);
  /// By name (InvalidInput "control: expected a name of the rig, got \"x\"").
  void setControl(const std::string& name, float value);
  void setControls(const Eigen::VectorXf& x);
  /// Records the current state for undo before an edit (slider drag start, key, delete, reset, pose load).
  void beginEdit(const std::string& label);
  void resetControls();
  bool symmetryLock = false;
  /// Index of the mirror control (name with _L ↔ _R, Left ↔ Right), or -1.
  int mirrorOf(int c) const { return c >= 0 && c < static_cast<int>(mirror_.size()) ? mirror_[c] : -1; }

  // [SECTION] startup and poses
  /// The controls a run starts on (the window and --headless): the pose file, else the clip file (imported) at
  /// `time` (default: its midpoint), else the rig's first clip at `time` / its midpoint, else zeros. Returns the
  /// warnings ("p.json: control \"x\" is not in the rig; ignored", "c.csv: 2 channel(s) drive no control: a b").
  std::vector<std::string> applyStartupPose(const std::string& posePath, const std::string& clipPath,
                                            std::optional<double> time);
  /// The channels of applyStartupPose's clip file that drive nothing (the window lists them in its popup).
  const std::vector<std::string>& startupUnmapped() const { return startupUnmapped_; }
  /// Saves x (marks the pose saved).
  void savePose(const std::string& path);
  /// Applies a pose file (undoable); returns the control names it had that the rig lacks.
  std::vector<std::string> loadPose(const std::string& path);

  // [SECTION] clips and timeline
  /// Imports a Live Link Face CSV (.csv) or the animations of a glTF file (.glb/.gltf: a rig or a clip file; weights
  /// and joint tracks, core::loadRigAnimations) as timeline clips (undoable) and makes the first one active. Returns
  /// the channels that drive nothing (shown in a popup). Throws FileError / InvalidInput (also for a clip that drives
  /// nothing at all, naming it and its channels).
  std::vector<std::string> importClip(const std::string& path);
  const std::vector<TimelineClip>& clips() const { return clips_; }
  int activeClip() const { return active_; }
  void setActiveClip(int i);  ///< -1 = none; resets the playhead to 0
  /// The active clip's keys / the whole timeline clip, or null.
  const core::Clip* clip() const { return active_ >= 0 ? &clips_[active_].keys : nullptr; }
  const TimelineClip* timelineClip() const { return active_ >= 0 ? &clips_[active_] : nullptr; }
  /// A new keyless clip of `length` seconds at `fps` (clip_edit.h's newClip checks both), made active (undoable).
  void newClip(const std::string& name, double length, double fps);
  /// The active clip's length (clamped to >= its last key) and frame rate (kClipFrameRates), undoable.
  void setClipLength(double length);
  void setClipFps(double fps);
  Playback& playback() { return playback_; }
  const Playback& playback() const { return playback_; }
  /// Play / pause the active clip (from 0 when at or past its end without loop).
  void play();
  void togglePlay();
  /// Advances playback by wall-clock dt; when the playhead moved, x ← clip(t). Returns true then.
  bool tick(double wallDt);
  /// Scrub: moves the playhead and samples the clip. Paused, t may go past the clip's end (not before 0).
  void seek(double t);
  void step(int frames);      ///< frame step at the clip's frame rate (pauses)
  /// The skeleton's pose at the playhead (the active clip's joint tracks sampled there) for a rig with a skin, or
  /// null: the rest pose (no skin, no joint tracks, no clip). Pass it to the evaluator with the controls.
  const core::SkinPose* skinPose() const { return skinPose_.empty() ? nullptr : &skinPose_; }
  /// The clip's frame rate, or the display rate (Playback::targetFps) without a clip.
  double frameRate() const;

  // [SECTION] keys
  /// Keys the current x at the playhead, snapped to the clip's frames (undoable); a key past the end extends the
  /// clip. Creates a clip ("keyed", kDefaultClipLength, kDefaultClipFps) when none is active. On a dense capture
  /// it adds an offset to the layer instead, easing over easeFrames on each side. Returns the key's (or the
  /// offset's) index.
  int keyCurrentPose();
  /// Deletes the key at the playhead (within half a frame) — on a dense capture the layer's offset there first;
  /// returns false when there is none there.
  bool deleteKeyAtPlayhead();
  /// Moves key k of the active clip to time t (snapped to its frames; undoable; past the end extends the clip).
  /// Returns its new index. Throws InvalidInput (clip_edit.h's moveKey).
  int moveKey(int k, double t);
  /// Copies key k's pose; pastes it as a key at the playhead (undoable). pasteKey returns false with nothing copied.
  void copyKey(int k);
  bool pasteKey();
  bool hasCopiedKey() const { return copiedKey_.has_value(); }
  /// The active clip's interpolation (undoable).
  void setInterpolation(core::Interpolation interpolation);
  /// Frames over which an edit of a dense capture eases in and out (>= 1).
  int easeFrames = 10;
  /// Adds the layer into the keys of the active clip and clears it; clears it without that (undoable).
  void bakeLayer();
  void clearLayer();

  // [SECTION] export
  /// Writes the rig with the active clip (layer baked) added (replacing a clip of the same name) through
  /// core::saveRig; marks the clips saved.
  void exportClip(const std::string& path);
  /// Writes the active clip alone (layer baked) with its joint tracks: .glb/.gltf a clip file for this rig
  /// (core::saveGltfClips: weights, and TRS channels on the skeleton's nodes by name), .csv a Live Link Face CSV of
  /// every frame of [0, length] at the clip's rate (core::saveLiveLinkCsv; head / eye joint rotations as HeadYaw …
  /// RightEyeRoll, core::headEyeChannels). Returns what the file does not carry (CSV: the controls no Live Link
  /// channel reads, "<node> <path>" of joint tracks other than head / eye rotations). Marks the clips saved. Throws
  /// FileError for another extension, InvalidInput for a clip with neither keys nor joint tracks.
  std::vector<std::string> exportClipOnly(const std::string& path);
  /// The path the active clip was last saved / exported to ("" when never).
  std::string clipPath() const;

  // [SECTION] unsaved work
  bool unsaved() const { return poseEdited_ || clipsEdited_; }
  bool poseEdited() const { return poseEdited_; }
  bool clipsEdited() const { return clipsEdited_; }
  /// Incremented by every change of x, the clips or the playhead the user made (not by playback).
  std::uint64_t changeCount() const { return changes_; }
  /// The user's work as the recovery journal saves and restores it.
  struct Work {
    Eigen::VectorXf x;
    std::vector<TimelineClip> clips;
    int active = -1;
    double time = 0.0;
    bool poseEdited = false, clipsEdited = false;
  };
  Work work() const;
  /// Puts saved work back (undoable). Throws InvalidInput when x or a clip does not fit the current rig.
  void restoreWork(Work w);

  // [SECTION] undo
  bool undo();
  bool redo();
  const UndoStack& history() const { return undo_; }

 private:
  void dropBuild();
  void installRig(std::shared_ptr<core::Rig> rig, std::unique_ptr<RepresentationSet> reps, const std::string& path);
  EditState snapshot() const;
  void restore(EditState s);
  void sampleClip();
  TimelineClip& activeOrNew();
  std::vector<std::string> importClipFile(const std::string& path, bool asEdit);
  void clampPlayback();
  void edited(bool clips);

  int demoResolution_ = 1;
  std::string blobPath_;
  std::shared_ptr<core::Rig> rig_;
  std::unique_ptr<RepresentationSet> reps_;
  std::string rigPath_;
  core::Representation representation_ = core::Representation::Dense;
  std::unique_ptr<BackgroundHssBuild> build_;
  std::vector<std::unique_ptr<BackgroundHssBuild>> dropped_;  ///< cancelled or for a replaced rig, maybe running
  Eigen::VectorXf x_;
  std::vector<std::string> startupUnmapped_;
  core::SkinPose skinPose_;  ///< sampled with x_ when the active clip moves joints; empty = rest
  std::vector<int> mirror_;
  std::vector<TimelineClip> clips_;
  std::vector<std::string> clipPaths_;  ///< per clip: where it was last saved
  int active_ = -1;
  Playback playback_;
  UndoStack undo_;
  std::optional<Eigen::VectorXf> copiedKey_;
  bool poseEdited_ = false, clipsEdited_ = false;
  std::uint64_t changes_ = 0;
};

/// "<dir>/<stem>.hss" for "<dir>/<stem>.<ext>" (or "<path>.hss" for a folder).
std::string blobPathBeside(const std::string& rigPath);

/// What `faceplay` (window and --headless) does first: opens options' rig (the demo rig when none) with its blob,
/// switches to --repr (`auto`: RepresentationSet::chooseAutomatically, for the device --device resolves to), applies the startup pose (applyStartupPose); warnings go to `err` as "faceplay: warning:
/// ...". Throws what those throw (the caller prints "faceplay: error: ..." and exits 1).
void startSession(PlayerSession& session, const AppOptions& options, std::ostream& err);

/// What of the rig's file the player does not use, one line each (core::Rig::unused): startSession prints them as
/// notes, opening a rig lists them in the popup.
std::vector<std::string> unusedLines(const core::Rig& rig);

}  // namespace fplay::app
