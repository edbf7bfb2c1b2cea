// player_session.cpp — the player's model: rig switching, background builds, controls with symmetry, clips, keys,
// undo, the startup pose.
#include "app/faceplay/player_session.h"

#include <cmath>
#include <filesystem>

#include "app/faceplay/clip_edit.h"
#include "app/faceplay/pose_io.h"
#include "core/clip_binding.h"
#include "core/demo_rig.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/gltf_io.h"
#include "core/livelink_csv.h"
#include "core/rig_io.h"

namespace fplay::app {

namespace fs = std::filesystem;

std::string blobPathBeside(const std::string& rigPath) {
  fs::path p(rigPath);
  if (fs::is_directory(p)) return (p.lexically_normal().string() + ".hss");
  p.replace_extension(".hss");
  return p.string();
}

namespace {
std::vector<int> mirrorTable(const std::vector<std::string>& names) {
  std::vector<int> m(names.size(), -1);
  auto swapSide = [](const std::string& n) -> std::string {
    auto ends = [&](const std::string& s) { return n.size() > s.size() && n.compare(n.size() - s.size(), s.size(), s) == 0; };
    const std::pair<const char*, const char*> pairs[] = {{"_L", "_R"}, {"_R", "_L"}, {"Left", "Right"}, {"Right", "Left"}};
    for (const auto& [a, b] : pairs)
      if (ends(a)) return n.substr(0, n.size() - std::string(a).size()) + b;
    return "";
  };
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string other = swapSide(names[i]);
    if (other.empty()) continue;
    for (std::size_t j = 0; j < names.size(); ++j)
      if (names[j] == other) m[i] = static_cast<int>(j);
  }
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
}

void PlayerSession::openRig(core::Rig rig, const std::string& label) {
  rig.validate(label);
  auto shared = std::make_shared<core::Rig>(std::move(rig));
  auto reps = std::make_unique<RepresentationSet>(shared);
  installRig(std::move(shared), std::move(reps), "");
}

void PlayerSession::installRig(std::shared_ptr<core::Rig> rig, std::unique_ptr<RepresentationSet> reps,
                               const std::string& path) {
  dropBuild();  // it would be installed into the old set
  rig_ = std::move(rig);
  reps_ = std::move(reps);
  rigPath_ = path;
  representation_ = core::Representation::Dense;
  x_ = Eigen::VectorXf::Zero(rig_->nControls());
  mirror_ = mirrorTable(rig_->rules.controls);
  clips_.clear();
  for (const core::Clip& c : rig_->clips)
    clips_.push_back(core::toControlClip(c, core::bindClip(c, rig_->rules), rig_->rules, kTimelineClip));
  undo_.clear();
  playback_ = Playback();
  active_ = -1;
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
}

void PlayerSession::beginEdit(const std::string& label) { undo_.push(snapshot(), label); }

void PlayerSession::resetControls() {
  beginEdit("reset controls");
  x_.setZero();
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
    const auto unmapped = importClip(clipPath);
    if (!unmapped.empty()) {
      std::string w = clipPath + ": " + std::to_string(unmapped.size()) + " channel(s) drive no control:";
      for (const auto& u : unmapped) w += " " + u;
      warnings.push_back(w);
    }
  }
  if (const core::Clip* c = clip()) seek(time ? *time : 0.5 * (c->startTime() + c->endTime()));
  return warnings;
}

void startSession(PlayerSession& session, const AppOptions& o, std::ostream& err) {
  session.openRig(o.rigPath, o.hssPath, o.demoResolution);
  session.setRepresentation(core::parseRepresentation(o.representation));
  for (const auto& w : session.applyStartupPose(o.posePath, o.clipPath, o.time))
    err << "faceplay: warning: " << w << "\n";
  // The default face in the window: its clip plays from the start (headless keeps the midpoint / --time).
  if (o.defaultRig && !o.headless && o.posePath.empty() && o.clipPath.empty() && !o.time && session.clip()) {
    session.seek(session.clip()->startTime());
    session.playback().play();
  }
}

void PlayerSession::savePose(const std::string& path) const { app::savePose(path, *rig_, x_); }

std::vector<std::string> PlayerSession::loadPose(const std::string& path) {
  LoadedPose p = app::loadPose(path, *rig_);
  beginEdit("load pose");
  x_ = p.x;
  return p.unknown;
}

std::vector<std::string> PlayerSession::importClip(const std::string& path) {
  const std::string ext = core::fileExtension(path);
  std::vector<core::Clip> imported;
  std::vector<std::string> unmapped;
  if (ext == ".csv") {
    core::Clip c = core::loadLiveLinkCsv(path);
    if (c.name.empty()) c.name = fs::path(path).stem().string();
    const core::ClipBinding b = core::bindClip(c, rig_->rules);
    unmapped = b.unmapped;
    imported.push_back(core::toControlClip(c, b, rig_->rules, kTimelineClip));
  } else if (ext == ".glb" || ext == ".gltf") {
    const std::vector<core::Clip> clips = core::loadGltfClips(path);  // the clips alone: B is not read
    if (clips.empty()) throw FileError(path + ": expected at least one animation, got none");
    for (const core::Clip& c : clips) {
      const core::ClipBinding b = core::bindClip(c, rig_->rules);
      for (const auto& u : b.unmapped) unmapped.push_back(c.name + ": " + u);
      imported.push_back(core::toControlClip(c, b, rig_->rules, kTimelineClip));
    }
  } else {
    throw FileError(path + ": clip import: expected a .csv (Live Link Face) or .glb/.gltf file, got \"" + ext + "\"");
  }
  const int first = static_cast<int>(clips_.size());
  for (auto& c : imported) clips_.push_back(std::move(c));
  setActiveClip(first);
  return unmapped;
}

void PlayerSession::setActiveClip(int i) {
  if (i < -1 || i >= static_cast<int>(clips_.size()))
    throw InvalidInput("clip: expected -1.." + std::to_string(clips_.size() - 1) + ", got " + std::to_string(i));
  active_ = i;
  playback_.pause();
  if (i >= 0) {
    playback_.setRange(clips_[i].startTime(), clips_[i].endTime());
    playback_.seek(clips_[i].startTime());
  } else {
    playback_.setRange(0.0, 0.0);
  }
}

void PlayerSession::sampleClip() {
  if (active_ >= 0) x_ = clips_[active_].sample(playback_.time());
}

bool PlayerSession::tick(double wallDt) {
  if (active_ < 0) return false;
  const bool moved = playback_.advance(wallDt);
  if (moved) sampleClip();
  return moved;
}

void PlayerSession::seek(double t) {
  playback_.seek(t);
  sampleClip();
}

void PlayerSession::step(int frames) {
  playback_.step(frames);
  sampleClip();
}

int PlayerSession::keyCurrentPose() {
  beginEdit("key pose");
  if (active_ < 0) {
    clips_.push_back(singleKeyClip(rig_->rules, x_, "keyed"));
    active_ = static_cast<int>(clips_.size()) - 1;
    playback_.setRange(0.0, 0.0);
    return 0;
  }
  const int k = keyPose(clips_[active_], playback_.time(), x_);
  playback_.setRange(clips_[active_].startTime(), clips_[active_].endTime());
  return k;
}

bool PlayerSession::deleteKeyAtPlayhead() {
  if (active_ < 0) return false;
  core::Clip& c = clips_[active_];
  const int k = keyNear(c, playback_.time(), 0.5 / playback_.targetFps);
  if (k < 0 || c.nKeys() <= 1) return false;
  beginEdit("delete key");
  deleteKey(c, k);
  playback_.setRange(c.startTime(), c.endTime());
  return true;
}

void PlayerSession::exportClip(const std::string& path) const {
  if (active_ < 0) throw InvalidInput("export clip: expected an active clip, got none");
  core::Rig out = *rig_;
  const core::Clip& c = clips_[active_];
  bool replaced = false;
  for (auto& existing : out.clips)
    if (existing.name == c.name) {
      existing = c;
      replaced = true;
    }
  if (!replaced) out.clips.push_back(c);
  core::saveRig(out, path);
}

EditState PlayerSession::snapshot() const {
  EditState s;
  s.x = x_;
  s.clipIndex = active_;
  if (active_ >= 0) s.clip = clips_[active_];
  return s;
}

void PlayerSession::restore(EditState s) {
  x_ = std::move(s.x);
  if (s.clip && s.clipIndex >= 0) {
    if (s.clipIndex < static_cast<int>(clips_.size())) {
      clips_[s.clipIndex] = std::move(*s.clip);
    } else {
      clips_.push_back(std::move(*s.clip));
    }
    active_ = s.clipIndex;
    playback_.setRange(clips_[active_].startTime(), clips_[active_].endTime());
  } else if (s.clipIndex < 0 && active_ >= 0 && active_ == static_cast<int>(clips_.size()) - 1 &&
             clips_[active_].name == "keyed") {
    clips_.pop_back();  // undoing the first key removes the clip it created
    active_ = -1;
    playback_.setRange(0.0, 0.0);
  }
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
