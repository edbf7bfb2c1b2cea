// player_session.h — everything the player edits, without GL or ImGui (so tests drive it directly): the rig and its
// representations, the background HSS builds, the primary controls x, the symmetry lock, the clips and the playhead,
// undo/redo, pose files, clip import/export, and the startup policy (which pose a run starts on). The window
// (app_window.h), the panels and the headless renderer all work through this.
//
// Conventions: x has nControls() values; a clip in the session is a control clip (clip_edit.h). When the playhead
// moves (play, scrub, frame step) x ← clip.sample(t); slider edits then override x until the playhead moves again.
#pragma once
#include <Eigen/Core>
#include <memory>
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
  /// control for an index out of range or a non-finite value. Does not record undo (see beginEdit).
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
  void savePose(const std::string& path) const;
  /// Applies a pose file (undoable); returns the control names it had that the rig lacks.
  std::vector<std::string> loadPose(const std::string& path);

  // [SECTION] clips and timeline
  /// Imports a Live Link Face CSV (.csv) or the clips of a glTF file (.glb/.gltf) as control clips and makes the
  /// first one active. Returns the unmapped channel names (shown in a popup). Throws FileError / InvalidInput.
  std::vector<std::string> importClip(const std::string& path);
  const std::vector<core::Clip>& clips() const { return clips_; }
  int activeClip() const { return active_; }
  void setActiveClip(int i);  ///< -1 = none; resets the playhead to the clip start
  const core::Clip* clip() const { return active_ >= 0 ? &clips_[active_] : nullptr; }
  Playback& playback() { return playback_; }
  const Playback& playback() const { return playback_; }
  /// Advances playback by wall-clock dt; when the playhead moved, x ← clip(t). Returns true then.
  bool tick(double wallDt);
  void seek(double t);        ///< scrub: moves the playhead and samples the clip
  void step(int frames);      ///< frame step (pauses)
  /// Keys the current x at the playhead (undoable). Creates a clip when none is active.
  int keyCurrentPose();
  /// Deletes the key at the playhead (within half a frame); returns false when there is none there.
  bool deleteKeyAtPlayhead();
  /// Writes the rig with the active clip added (replacing a clip of the same name) through core::saveRig.
  void exportClip(const std::string& path) const;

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

  std::shared_ptr<core::Rig> rig_;
  std::unique_ptr<RepresentationSet> reps_;
  std::string rigPath_;
  core::Representation representation_ = core::Representation::Dense;
  std::unique_ptr<BackgroundHssBuild> build_;
  std::vector<std::unique_ptr<BackgroundHssBuild>> dropped_;  ///< cancelled or for a replaced rig, maybe running
  Eigen::VectorXf x_;
  std::vector<int> mirror_;
  std::vector<core::Clip> clips_;
  int active_ = -1;
  Playback playback_;
  UndoStack undo_;
};

/// "<dir>/<stem>.hss" for "<dir>/<stem>.<ext>" (or "<path>.hss" for a folder).
std::string blobPathBeside(const std::string& rigPath);

/// What `faceplay` (window and --headless) does first: opens options' rig (the demo rig when none) with its blob,
/// switches to --repr, applies the startup pose (applyStartupPose); warnings go to `err` as "faceplay: warning:
/// ...". Throws what those throw (the caller prints "faceplay: error: ..." and exits 1).
void startSession(PlayerSession& session, const AppOptions& options, std::ostream& err);

/// What of the rig's file the player does not use or runs only on the CPU, one line each (core::Rig::unused, and
/// the skin when there is one): startSession prints them as notes, opening a rig lists them in the popup.
std::vector<std::string> unusedLines(const core::Rig& rig);

}  // namespace fplay::app
