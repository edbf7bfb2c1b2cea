// clip_edit.cpp — key editing of the timeline's control clip.
#include "app/faceplay/clip_edit.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace fplay::app {

core::Clip singleKeyClip(const core::RigRules& rules, const Eigen::VectorXf& x, const std::string& name) {
  core::Clip c;
  c.name = name;
  c.channels = rules.controls;
  c.times = {0.0};
  c.values = x.transpose();
  return c;
}

int keyPose(core::Clip& clip, double t, const Eigen::VectorXf& x) {
  if (x.size() != clip.nChannels())
    throw InvalidInput("keyPose: x: expected " + std::to_string(clip.nChannels()) + " values, got " +
                       std::to_string(x.size()));
  if (!std::isfinite(t)) throw InvalidInput("keyPose: time: expected a finite number, got " + std::to_string(t));
  const int near = keyNear(clip, t, kKeyTimeTolerance);
  if (near >= 0) {
    clip.values.row(near) = x.transpose();
    return near;
  }
  const int k = static_cast<int>(std::lower_bound(clip.times.begin(), clip.times.end(), t) - clip.times.begin());
  clip.times.insert(clip.times.begin() + k, t);
  Eigen::MatrixXf v(clip.nKeys(), clip.nChannels());
  if (k > 0) v.topRows(k) = clip.values.topRows(k);
  v.row(k) = x.transpose();
  if (clip.nKeys() - 1 - k > 0) v.bottomRows(clip.nKeys() - 1 - k) = clip.values.bottomRows(clip.nKeys() - 1 - k);
  clip.values = std::move(v);
  clip.inTangents.resize(0, 0);
  clip.outTangents.resize(0, 0);
  return k;
}

int keyNear(const core::Clip& clip, double t, double tolerance) {
  int best = -1;
  double bestD = tolerance;
  for (int k = 0; k < clip.nKeys(); ++k) {
    const double d = std::abs(clip.times[k] - t);
    if (d <= bestD) {
      bestD = d;
      best = k;
    }
  }
  return best;
}

void deleteKey(core::Clip& clip, int k) {
  if (k < 0 || k >= clip.nKeys())
    throw InvalidInput("deleteKey: key: expected 0.." + std::to_string(clip.nKeys() - 1) + ", got " + std::to_string(k));
  if (clip.nKeys() == 1) throw InvalidInput("deleteKey: clip \"" + clip.name + "\": cannot delete its only key");
  clip.times.erase(clip.times.begin() + k);
  Eigen::MatrixXf v(clip.nKeys(), clip.nChannels());
  if (k > 0) v.topRows(k) = clip.values.topRows(k);
  if (clip.nKeys() - k > 0) v.bottomRows(clip.nKeys() - k) = clip.values.bottomRows(clip.nKeys() - k);
  clip.values = std::move(v);
}

}  // namespace fplay::app
