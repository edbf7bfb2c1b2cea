// player_session.cpp — the player's model: rig switching, background builds, controls with symmetry, clips, keys,
// undo, the startup pose.
#include "app/faceplay/player_session.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "app/faceplay/clip_edit.h"
#include "app/faceplay/evaluator_device.h"
#include "app/faceplay/pose_io.h"
#include "core/clip_binding.h"
#include "core/demo_rig.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/gltf_io.h"
#include "core/head_skin.h"
#include "core/livelink_csv.h"
#include "core/rig_animation.h"
#include "core/rig_io.h"
#include "core/rig_symmetry.h"
#include "core/text.h"

namespace fplay::app {

namespace fs = std::filesystem;

std::string blobPathBeside(const std::string& rigPath) {
  fs::path p(rigPath);
  if (fs::is_directory(p)) return (p.lexically_normal().string() + ".hss");
  p.replace_extension(".hss");
  return p.string();
}

namespace {
/// The L/R lock's partner of each control, -1 for none: core::mirrorControls (the manipulator's symmetry pairs the
/// same controls), whose unpaired controls map to themselves.
std::vector<int> mirrorTable(const std::vector<std::string>& names) {
  std::vector<int> m = core::mirrorControls(names);
  for (std::size_t c = 0; c < m.size(); ++c)
    if (m[c] == static_cast<int>(c)) m[c] = -1;
  return m;
}
}  // namespace

PlayerSession::~PlayerSession() { stopBuilds(); }

void PlayerSession::openRig(const std::string& path, const std::string& hssPath, int demoResolution) {
  auto rig = std::make_shared<core::Rig>();
  if (path.empty()) {
    core::DemoRigOptions o;
    o.resolution = demoResolution;
    *rig = core::makeDemoRig(o);
  } else {
    *rig = core::loadRig(path);
  }
  auto reps = std::make_unique<RepresentationSet>(rig);
  std::string blob = hssPath;
  if (blob.empty() && !path.empty() && fs::exists(blobPathBeside(path))) blob = blobPathBeside(path);
  if (!blob.empty()) reps->attachBlob(blob);
  installRig(std::move(rig), std::move(reps), path);
  demoResolution_ = demoResolution;
  blobPath_ = blob;
}

void PlayerSession::openRig(core::Rig rig, const std::string& label) {
  rig.validate(label);
  auto shared = std::make_shared<core::Rig>(std::move(rig));
  auto reps = std::make_unique<RepresentationSet>(shared);
  installRig(std::move(shared), std::move(reps), "");
  demoResolution_ = 1;
  blobPath_.clear();
}

void PlayerSession::installRig(std::shared_ptr<core::Rig> rig, std::unique_ptr<RepresentationSet> reps,
                               const std::string& path) {
  dropBuild();  // it would be installed into the old set
  rig_ = std::move(rig);
  reps_ = std::move(reps);
  rigPath_ = path;
  representation_ = core::Representation::Dense;
  // the rig's rest pose (a glTF file's default weights), else all 0
  x_ = Eigen::VectorXf::Zero(rig_->nControls());
  if (rig_->restPose.size() == rig_->nControls()) x_ = rig_->restPose;
  mirror_ = mirrorTable(rig_->rules.controls);
  clips_.clear();
  auto skeletalOf = [&](const std::string& name) {  // a glTF animation's joint tracks go with its weights
    for (const core::SkeletalClip& s : rig_->skeletalClips)
      if (s.name == name) return s;
    return core::SkeletalClip();
  };
  for (const core::Clip& c : rig_->clips)
    clips_.push_back(importedClip(core::toControlClip(c, core::bindClip(c, rig_->rules), rig_->rules, kTimelineClip),
                                  skeletalOf(c.name)));
  for (const core::SkeletalClip& s : rig_->skeletalClips) {
    bool paired = false;
    for (const core::Clip& c : rig_->clips) paired = paired || c.name == s.name;
    core::Clip named;
    named.name = s.name;
    if (!paired) clips_.push_back(importedClip(named, s, &rig_->rules));
  }
  clipPaths_.assign(clips_.size(), "");
  undo_.clear();
  playback_ = Playback();
  active_ = -1;
  copiedKey_.reset();
  poseEdited_ = clipsEdited_ = false;
  ++changes_;
  setActiveClip(clips_.empty() ? -1 : 0);
}

void PlayerSession::attachBlob(const std::string& path) {
  reps_->attachBlob(path);
}

void PlayerSession::setRepresentation(core::Representation r) {
  reps_->get(r);
  representation_ = r;
}

// [SECTION] background builds

void PlayerSession::dropBuild() {
  if (!build_) return;
  build_->cancel();
  dropped_.push_back(std::move(build_));
}

void PlayerSession::startBuild(core::Representation r) {
  RepresentationSet::defaultHssOptions(r);  // InvalidInput for a non-HSS representation
  if (build_ && build_->representation() == r) return;
  dropBuild();
  build_ = std::make_unique<BackgroundHssBuild>(rig_, r);
}

std::optional<double> PlayerSession::pollBuild() {
  for (auto it = dropped_.begin(); it != dropped_.end();)  // an ended thread joins at once
    it = (*it)->done() ? dropped_.erase(it) : it + 1;
  if (!build_ || !build_->done()) return std::nullopt;
  const std::unique_ptr<BackgroundHssBuild> b = std::move(build_);
  reps_->adopt(b->representation(), b->result());  // result() rethrows the build's error
  setRepresentation(b->representation());
  return b->seconds();
}

void PlayerSession::cancelBuild() { dropBuild(); }

int PlayerSession::stopBuilds() {
  dropBuild();
  int running = 0;
  for (const auto& b : dropped_) running += b->done() ? 0 : 1;
  dropped_.clear();  // each destructor joins its thread
  return running;
}

void PlayerSession::setControl(int c, float value) {
  if (c < 0 || c >= rig_->nControls())
    throw InvalidInput("control: expected index 0.." + std::to_string(rig_->nControls() - 1) + ", got " +
                       std::to_string(c));
  if (!std::isfinite(value))
    throw InvalidInput("control \"" + rig_->rules.controls[c] + "\": expected a finite value, got " +
                       std::to_string(value));
  x_[c] = value;
  if (symmetryLock && mirror_[c] >= 0) x_[mirror_[c]] = value;
  edited(false);
}

void PlayerSession::setControl(const std::string& name, float value) {
  const int c = rig_->controlIndex(name);
  if (c < 0) throw InvalidInput("control: expected a name of the rig \"" + rig_->name + "\", got \"" + name + "\"");
  setControl(c, value);
}

void PlayerSession::setControls(const Eigen::VectorXf& x) {
  if (x.size() != rig_->nControls())
    throw InvalidInput("controls: expected " + std::to_string(rig_->nControls()) + " values, got " +
                       std::to_string(x.size()));
  x_ = x;
  edited(false);
}

void PlayerSession::beginEdit(const std::string& label) { undo_.push(snapshot(), label); }

void PlayerSession::edited(bool clips) {
  (clips ? clipsEdited_ : poseEdited_) = true;
  ++changes_;
}

void PlayerSession::resetControls() {
  beginEdit("reset controls");
  x_.setZero();
  edited(false);
}

// [SECTION] startup and poses

std::vector<std::string> PlayerSession::applyStartupPose(const std::string& posePath, const std::string& clipPath,
                                                         std::optional<double> time) {
  std::vector<std::string> warnings;
  if (!posePath.empty()) {
    for (const auto& u : loadPose(posePath))
      warnings.push_back(posePath + ": control \"" + u + "\" is not in the rig; ignored");
    return warnings;
  }
  if (!clipPath.empty()) {
    const auto unmapped = importClipFile(clipPath, /*asEdit=*/false);
    startupUnmapped_ = unmapped;
    if (!unmapped.empty()) {
      std::string w = clipPath + ": " + std::to_string(unmapped.size()) + " channel(s) drive no control:";
      for (const auto& u : unmapped) w += " " + u;
      warnings.push_back(w);
    }
  }
  if (const core::Clip* c = clip())
    seek(time ? *time
              : c->nKeys() > 0 ? 0.5 * (c->startTime() + c->endTime()) : 0.5 * timelineClip()->length);
  poseEdited_ = clipsEdited_ = false;  // the start is what the files hold
  return warnings;
}

void startSession(PlayerSession& session, const AppOptions& o, std::ostream& err) {
  session.openRig(o.rigPath, o.hssPath, o.demoResolution);
  if (o.representation == kAutoRepresentation) {
    AutoChoiceOptions ao;
    ao.meshUnit = o.meshUnit;
    ao.cudaDevice = wantsCuda(o.device, core::Representation::Dense);
    session.setRepresentation(session.representations().chooseAutomatically(ao).choice().representation);
  } else {
    session.setRepresentation(core::parseRepresentation(o.representation));
  }
  for (const auto& w : session.applyStartupPose(o.posePath, o.clipPath, o.time))
    err << "faceplay: warning: " << w << "\n";
  for (const auto& u : unusedLines(session.rig())) err << "faceplay: note: " << session.rig().name << ": " << u << "\n";
  // The default face in the window: its clip plays from the start (headless keeps the midpoint / --time).
  if (o.defaultRig && !o.headless && o.posePath.empty() && o.clipPath.empty() && !o.time && session.clip()) {
    session.seek(session.clip()->startTime());
    session.playback().play();
  }
}

std::vector<std::string> unusedLines(const core::Rig& rig) {
  // A skin is used (its clips play); that the CUDA frame path does not run it yet is the evaluator's note
  // (makeFrameEvaluator: "FrameGpu: rig ... has a skin ... evaluated on the CPU").
  return rig.unused;
}

void PlayerSession::savePose(const std::string& path) {
  app::savePose(path, *rig_, x_);
  poseEdited_ = false;
}

std::vector<std::string> PlayerSession::loadPose(const std::string& path) {
  LoadedPose p = app::loadPose(path, *rig_);
  beginEdit("load pose");
  x_ = p.x;
  edited(false);
  poseEdited_ = false;  // the pose is the file's
  return p.unknown;
}

std::vector<std::string> PlayerSession::importClip(const std::string& path) { return importClipFile(path, true); }

std::vector<std::string> PlayerSession::importClipFile(const std::string& path, bool asEdit) {
  const std::string ext = core::fileExtension(path);
  if (ext != ".csv" && ext != ".glb" && ext != ".gltf")
    throw FileError(path + ": clip import: expected a .csv (Live Link Face) or .glb/.gltf file, got \"" + ext + "\"");
  std::vector<TimelineClip> imported;
  std::vector<std::string> unmapped;
  // glTF: the file's animations alone (B is not read); a clip driving nothing throws (rig_animation.h)
  for (core::RigAnimation& a : core::loadRigAnimations(path, *rig_, kTimelineClip)) {
    unmapped.insert(unmapped.end(), a.unmapped.begin(), a.unmapped.end());
    if (a.controls.name.empty()) a.controls.name = fs::path(path).stem().string();
    imported.push_back(importedClip(std::move(a.controls), std::move(a.skeletal), &rig_->rules));
  }
  if (asEdit) beginEdit("import clip");
  const int first = static_cast<int>(clips_.size());
  for (auto& c : imported) {
    clips_.push_back(std::move(c));
    clipPaths_.push_back(path);
  }
  ++changes_;
  setActiveClip(first);
  return unmapped;
}

void PlayerSession::setActiveClip(int i) {
  if (i < -1 || i >= static_cast<int>(clips_.size()))
    throw InvalidInput("clip: expected -1.." + std::to_string(clips_.size() - 1) + ", got " + std::to_string(i));
  active_ = i;
  skinPose_.clear();  // the rest pose until the playhead moves over the clip's joint tracks
  playback_.pause();
  playback_.seek(0.0);
  clampPlayback();
}

void PlayerSession::clampPlayback() {
  if (active_ < 0) {
    playback_.setRange(0.0, 0.0);
    return;
  }
  TimelineClip& c = clips_[active_];
  c.length = std::max(c.length, c.keys.endTime());
  playback_.setRange(0.0, playback_.playing() ? c.length : std::max(c.length, playback_.time()));
}

void PlayerSession::sampleClip() {
  skinPose_.clear();
  if (active_ < 0) return;
  const TimelineClip& c = clips_[active_];
  if (std::optional<Eigen::VectorXf> x = c.sample(playback_.time())) x_ = std::move(*x);
  if (rig_->skin.present() && !c.skeletal.tracks.empty())
    skinPose_ = core::sampleSkinPose(rig_->skin, c.skeletal, playback_.time());
}

double PlayerSession::frameRate() const { return active_ >= 0 ? clips_[active_].fps : playback_.targetFps; }

void PlayerSession::play() {
  if (active_ < 0) return;
  playback_.setRange(0.0, clips_[active_].length);
  playback_.play();
}

void PlayerSession::togglePlay() {
  if (playback_.playing())
    playback_.pause();
  else
    play();
}

bool PlayerSession::tick(double wallDt) {
  if (active_ < 0) return false;
  const bool moved = playback_.advance(wallDt);
  if (moved) sampleClip();
  return moved;
}

void PlayerSession::seek(double t) {
  if (active_ >= 0 && !playback_.playing() && std::isfinite(t))  // paused: past the end is allowed
    playback_.setRange(0.0, std::max(clips_[active_].length, t));
  playback_.seek(t);
  if (active_ >= 0) clampPlayback();
  sampleClip();
}

void PlayerSession::step(int frames) {
  playback_.pause();
  const double fps = frameRate();
  seek((std::round(playback_.time() * fps) + frames) / fps);
}

TimelineClip& PlayerSession::activeOrNew() {
  if (active_ < 0) {
    clips_.push_back(app::newClip(rig_->rules, "keyed", kDefaultClipLength, kDefaultClipFps));
    clipPaths_.emplace_back();
    active_ = static_cast<int>(clips_.size()) - 1;
  }
  return clips_[active_];
}

void PlayerSession::newClip(const std::string& name, double length, double fps) {
  TimelineClip c = app::newClip(rig_->rules, name, length, fps);  // throws before anything changes
  beginEdit("new clip");
  clips_.push_back(std::move(c));
  clipPaths_.emplace_back();
  edited(true);
  setActiveClip(static_cast<int>(clips_.size()) - 1);
}

void PlayerSession::setClipLength(double length) {
  if (active_ < 0) throw InvalidInput("clip length: expected an active clip, got none");
  if (!std::isfinite(length) || length <= 0.0)
    throw InvalidInput("clip length: expected a finite number of seconds > 0, got " + core::describe(length));
  beginEdit("clip length");
  clips_[active_].length = std::max(length, clips_[active_].keys.endTime());
  edited(true);
  clampPlayback();
}

void PlayerSession::setClipFps(double fps) {
  if (active_ < 0) throw InvalidInput("clip frame rate: expected an active clip, got none");
  if (!core::isLiveLinkRate(fps))
    throw InvalidInput("clip frame rate: expected one of " + core::liveLinkRateList() + ", got " + core::describe(fps));
  beginEdit("clip frame rate");
  clips_[active_].fps = fps;
  edited(true);
}

int PlayerSession::keyCurrentPose() {
  beginEdit("key pose");
  TimelineClip& c = activeOrNew();
  const double t = std::max(0.0, c.snap(playback_.time()));
  int k;
  if (c.dense) {
    const Eigen::VectorXf current = *c.sample(t);
    k = c.layer.offsetTo(t, current, x_, easeFrames, 0.5 / c.fps);
  } else {
    k = keyPose(c.keys, t, x_);
  }
  edited(true);
  poseEdited_ = false;  // the pose is in the clip now
  clampPlayback();
  playback_.seek(t);
  return k;
}

bool PlayerSession::deleteKeyAtPlayhead() {
  if (active_ < 0) return false;
  TimelineClip& c = clips_[active_];
  const double tol = 0.5 / c.fps;
  const int e = c.layer.editNear(playback_.time(), tol);
  const int k = keyNear(c.keys, playback_.time(), tol);
  if (e < 0 && (k < 0 || c.keys.nKeys() <= 1)) return false;
  beginEdit(e >= 0 ? "delete offset" : "delete key");
  if (e >= 0)
    c.layer.edits.erase(c.layer.edits.begin() + e);
  else
    deleteKey(c.keys, k);
  edited(true);
  clampPlayback();
  sampleClip();
  return true;
}

int PlayerSession::moveKey(int k, double t) {
  if (active_ < 0) throw InvalidInput("move key: expected an active clip, got none");
  TimelineClip& c = clips_[active_];
  core::Clip moved = c.keys;
  const int to = app::moveKey(moved, k, c.snap(t));  // throws before anything changes
  beginEdit("move key");
  c.keys = std::move(moved);
  edited(true);
  clampPlayback();
  sampleClip();
  return to;
}

void PlayerSession::copyKey(int k) {
  if (active_ < 0 || k < 0 || k >= clips_[active_].keys.nKeys())
    throw InvalidInput("copy key: key: expected 0.." + std::to_string(active_ < 0 ? -1 : clips_[active_].keys.nKeys() - 1) +
                       ", got " + std::to_string(k));
  copiedKey_ = clips_[active_].keys.values.row(k).transpose();
}

bool PlayerSession::pasteKey() {
  if (!copiedKey_ || copiedKey_->size() != rig_->nControls()) return false;
  x_ = *copiedKey_;
  keyCurrentPose();
  return true;
}

void PlayerSession::setInterpolation(core::Interpolation interpolation) {
  if (active_ < 0) throw InvalidInput("interpolation: expected an active clip, got none");
  beginEdit("interpolation");
  app::setInterpolation(clips_[active_].keys, interpolation);
  edited(true);
  sampleClip();
}

void PlayerSession::bakeLayer() {
  if (active_ < 0 || clips_[active_].layer.empty()) return;
  beginEdit("bake layer");
  clips_[active_].keys = clips_[active_].baked();
  clips_[active_].layer.edits.clear();
  edited(true);
}

void PlayerSession::clearLayer() {
  if (active_ < 0 || clips_[active_].layer.empty()) return;
  beginEdit("clear layer");
  clips_[active_].layer.edits.clear();
  edited(true);
  sampleClip();
}

std::string PlayerSession::clipPath() const { return active_ >= 0 ? clipPaths_[active_] : std::string(); }

namespace {

/// The skeletal part of a timeline clip under the clip's name (how a glTF animation pairs weights and joints).
std::vector<core::SkeletalClip> jointTracksOf(const TimelineClip& tc) {
  if (tc.skeletal.tracks.empty()) return {};
  core::SkeletalClip s = tc.skeletal;
  s.name = tc.name();
  return {std::move(s)};
}

/// What the CSV export writes: every Live Link channel at every frame of [0, length] at the clip's rate — the
/// blendshape columns from the keys (toLiveLinkClip, sampled), HeadYaw … RightEyeRoll from the joint tracks
/// (core::headEyeChannels) where the rig's head / eyes turn — so the file holds what the timeline plays.
core::Clip liveLinkTake(const TimelineClip& tc, const core::Clip& keys, const core::Rig& rig,
                        std::vector<std::string>& notCarried) {
  core::Clip out;
  out.name = tc.name();
  out.channels = core::liveLinkChannels();
  const long long rows = static_cast<long long>(std::floor(tc.length * tc.fps + 1e-6)) + 1;
  for (long long i = 0; i < rows; ++i) out.times.push_back(static_cast<double>(i) / tc.fps);
  out.values = Eigen::MatrixXf::Zero(static_cast<Eigen::Index>(rows), out.nChannels());
  if (keys.nKeys() > 0) {
    const core::Clip ll = core::toLiveLinkClip(keys, rig.rules, &notCarried);
    for (long long i = 0; i < rows; ++i) out.values.row(static_cast<Eigen::Index>(i)) = ll.sample(out.times[i]).transpose();
  }
  const core::Clip joints = core::headEyeChannels(tc.skeletal, rig.skin, out.times);
  for (int c = 0; c < joints.nChannels(); ++c) {
    const auto col = std::find(out.channels.begin(), out.channels.end(), joints.channels[c]) - out.channels.begin();
    out.values.col(col) = joints.values.col(c);
  }
  const core::HeadEyeJoints he = core::headEyeJoints(rig.skin);
  for (const core::NodeTrack& tr : tc.skeletal.tracks)  // tracks Live Link has no column for
    if (tr.path != core::NodePath::Rotation || (tr.node != he.head && tr.node != he.leftEye && tr.node != he.rightEye))
      notCarried.push_back(rig.skin.nodes[static_cast<std::size_t>(tr.node)].name + " " +
                           core::enumName(core::kNodePathNames, tr.path));
  return out;
}

}  // namespace

void PlayerSession::exportClip(const std::string& path) {
  if (active_ < 0) throw InvalidInput("export clip: expected an active clip, got none");
  core::Rig out = *rig_;
  const core::Clip c = clips_[active_].baked();
  bool replaced = false;
  for (auto& existing : out.clips)
    if (existing.name == c.name && c.nKeys() > 0) {
      existing = c;
      replaced = true;
    }
  if (!replaced && c.nKeys() > 0) out.clips.push_back(c);
  for (core::SkeletalClip& s : jointTracksOf(clips_[active_])) {  // the joint tracks, under the same name
    bool replacedSkeletal = false;
    for (auto& existing : out.skeletalClips)
      if (existing.name == s.name) {
        existing = s;
        replacedSkeletal = true;
      }
    if (!replacedSkeletal) out.skeletalClips.push_back(std::move(s));
  }
  core::saveRig(out, path);
  clipsEdited_ = false;
}

std::vector<std::string> PlayerSession::exportClipOnly(const std::string& path) {
  if (active_ < 0) throw InvalidInput("export clip: expected an active clip, got none");
  const TimelineClip& tc = clips_[active_];
  if (tc.keys.nKeys() == 0 && tc.skeletal.tracks.empty())
    throw InvalidInput("export clip " + core::quoted(tc.name()) + ": expected at least one key, got none (press K)");
  const core::Clip c = tc.baked();
  const std::string ext = core::fileExtension(path);
  std::vector<std::string> notCarried;
  if (ext == ".glb" || ext == ".gltf") {
    core::saveGltfClips(*rig_, c.nKeys() > 0 ? std::vector<core::Clip>{c} : std::vector<core::Clip>{}, path,
                        jointTracksOf(tc));
  } else if (ext == ".csv") {
    core::saveLiveLinkCsv(liveLinkTake(tc, c, *rig_, notCarried), tc.fps, tc.length, path);
  } else {
    throw FileError(path + ": export clip: expected .glb / .gltf (a clip file) or .csv (Live Link Face), got " +
                    core::quoted(ext));
  }
  clipPaths_[active_] = path;
  clipsEdited_ = false;
  return notCarried;
}

PlayerSession::Work PlayerSession::work() const {
  return {x_, clips_, active_, playback_.time(), poseEdited_, clipsEdited_};
}

void PlayerSession::restoreWork(Work w) {
  if (w.x.size() != rig_->nControls())
    throw InvalidInput("restore: controls: expected " + std::to_string(rig_->nControls()) + " values, got " +
                       std::to_string(w.x.size()));
  for (const TimelineClip& c : w.clips) {
    if (c.keys.channels != rig_->rules.controls)
      throw InvalidInput("restore: clip " + core::quoted(c.name()) + ": expected the controls of rig " +
                         core::quoted(rig_->name) + ", got " + std::to_string(c.keys.nChannels()) + " other channels");
    if (c.keys.nKeys() > 0) c.keys.validate("restore: clip " + core::quoted(c.name()));
    if (!c.skeletal.tracks.empty()) c.skeletal.validate(rig_->skin, "restore: clip " + core::quoted(c.name()));
  }
  if (w.active < -1 || w.active >= static_cast<int>(w.clips.size()))
    throw InvalidInput("restore: active clip: expected -1.." + std::to_string(w.clips.size() - 1) + ", got " +
                       std::to_string(w.active));
  beginEdit("restore");
  const std::size_t n = w.clips.size();
  clips_ = std::move(w.clips);
  clipPaths_.resize(n);
  active_ = w.active;
  playback_.pause();
  clampPlayback();
  seek(w.time);
  x_ = std::move(w.x);
  poseEdited_ = w.poseEdited;
  clipsEdited_ = w.clipsEdited;
  ++changes_;
}

EditState PlayerSession::snapshot() const {
  EditState s;
  s.x = x_;
  s.clipIndex = active_;
  s.nClips = clips_.size();
  if (active_ >= 0) s.clip = clips_[active_];
  return s;
}

void PlayerSession::restore(EditState s) {
  x_ = std::move(s.x);
  while (clips_.size() > s.nClips) {  // clips made or imported after the snapshot
    clips_.pop_back();
    clipPaths_.pop_back();
  }
  if (s.clip && s.clipIndex >= 0) {
    if (s.clipIndex < static_cast<int>(clips_.size())) {
      clips_[s.clipIndex] = std::move(*s.clip);
    } else {
      clips_.push_back(std::move(*s.clip));
      clipPaths_.emplace_back();
    }
  }
  active_ = s.clipIndex < static_cast<int>(clips_.size()) ? s.clipIndex : -1;
  poseEdited_ = clipsEdited_ = true;
  ++changes_;
  clampPlayback();
}

bool PlayerSession::undo() {
  EditState cur = snapshot();
  if (!undo_.undo(cur)) return false;
  restore(std::move(cur));
  return true;
}

bool PlayerSession::redo() {
  EditState cur = snapshot();
  if (!undo_.redo(cur)) return false;
  restore(std::move(cur));
  return true;
}

}  // namespace fplay::app
