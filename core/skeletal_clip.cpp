// skeletal_clip.cpp — node TRS tracks sampled into a skin pose (skeletal_clip.h).
#include "core/skeletal_clip.h"

#include <algorithm>

#include "core/error.h"
#include "core/text.h"

namespace fplay::core {

double SkeletalClip::startTime() const {
  if (tracks.empty()) return 0.0;
  double t = tracks.front().keys.startTime();
  for (const auto& tr : tracks) t = std::min(t, tr.keys.startTime());
  return t;
}

double SkeletalClip::endTime() const {
  double t = startTime();
  for (const auto& tr : tracks) t = std::max(t, tr.keys.endTime());
  return t;
}

void SkeletalClip::validate(const Skin& skin, const std::string& where) const {
  const std::string cw = where + ": skeletal clip " + core::quoted(name);
  if (tracks.empty()) throw InvalidInput(cw + ": expected at least one track, got none");
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    const NodeTrack& tr = tracks[i];
    const std::string tw = cw + ": track " + std::to_string(i);
    if (tr.node < 0 || tr.node >= static_cast<int>(skin.nodes.size()))
      throw InvalidInput(tw + ": node " + std::to_string(tr.node) + " out of range [0, " +
                         std::to_string(skin.nodes.size()) + ")");
    const int nc = tr.path == NodePath::Rotation ? 4 : 3;
    if (tr.keys.nChannels() != nc)
      throw InvalidInput(tw + " (" + enumName(kNodePathNames, tr.path) + "): expected " + std::to_string(nc) +
                         " components, got " + std::to_string(tr.keys.nChannels()));
    tr.keys.validate(tw + " (" + skin.nodes[static_cast<std::size_t>(tr.node)].name + " " +
                     enumName(kNodePathNames, tr.path) + ")");
  }
}

namespace {

Eigen::Quaternionf sampleRotation(const Clip& c, double t) {
  if (c.interpolation != Interpolation::Linear || c.nKeys() < 2 || t <= c.times.front() || t >= c.times.back()) {
    const Eigen::VectorXf q = c.sample(t);
    return Eigen::Quaternionf(q(3), q(0), q(1), q(2)).normalized();
  }
  const auto it = std::upper_bound(c.times.begin(), c.times.end(), t);
  const auto k = static_cast<Eigen::Index>(it - c.times.begin()) - 1;
  const double s = (t - c.times[static_cast<std::size_t>(k)]) /
                   (c.times[static_cast<std::size_t>(k + 1)] - c.times[static_cast<std::size_t>(k)]);
  const Eigen::Quaternionf a(c.values(k, 3), c.values(k, 0), c.values(k, 1), c.values(k, 2));
  const Eigen::Quaternionf b(c.values(k + 1, 3), c.values(k + 1, 0), c.values(k + 1, 1), c.values(k + 1, 2));
  return a.normalized().slerp(static_cast<float>(s), b.normalized()).normalized();
}

}  // namespace

SkinPose sampleSkinPose(const Skin& skin, const SkeletalClip& clip, double t) {
  SkinPose pose = restPose(skin);
  for (const NodeTrack& tr : clip.tracks) {
    if (tr.node < 0 || tr.node >= static_cast<int>(pose.size()))
      throw InvalidInput("sampleSkinPose: clip " + core::quoted(clip.name) + ": node " + std::to_string(tr.node) +
                         " out of range [0, " + std::to_string(pose.size()) + ")");
    NodePose& p = pose[static_cast<std::size_t>(tr.node)];
    switch (tr.path) {
      case NodePath::Translation:
        p.t = tr.keys.sample(t).head<3>();
        break;
      case NodePath::Scale:
        p.s = tr.keys.sample(t).head<3>();
        break;
      case NodePath::Rotation:
        p.r = sampleRotation(tr.keys, t);
        break;
    }
  }
  return pose;
}

}  // namespace fplay::core
