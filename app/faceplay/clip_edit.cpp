// clip_edit.cpp — key editing of the timeline's control clip, interpolation, and the timeline clip (clip_edit.h).
#include "app/faceplay/clip_edit.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.h"
#include "core/text.h"

namespace fplay::app {

namespace {

/// Catmull-Rom tangents (clip_edit.h) when the clip is cubic; none otherwise.
void updateTangents(core::Clip& clip) {
  if (clip.interpolation != core::Interpolation::CubicSpline) {
    clip.inTangents.resize(0, 0);
    clip.outTangents.resize(0, 0);
    return;
  }
  const int K = clip.nKeys();
  Eigen::MatrixXf m = Eigen::MatrixXf::Zero(K, clip.nChannels());
  for (int k = 0; k < K && K > 1; ++k) {
    const int a = std::max(k - 1, 0), b = std::min(k + 1, K - 1);
    m.row(k) = (clip.values.row(b) - clip.values.row(a)) / static_cast<float>(clip.times[b] - clip.times[a]);
  }
  clip.inTangents = m;
  clip.outTangents = m;
}

/// Keys reordered by `order` (a permutation of 0..K-1).
void permuteKeys(core::Clip& clip, const std::vector<int>& order) {
  std::vector<double> t(order.size());
  Eigen::MatrixXf v(clip.nKeys(), clip.nChannels());
  for (std::size_t i = 0; i < order.size(); ++i) {
    t[i] = clip.times[order[i]];
    v.row(static_cast<Eigen::Index>(i)) = clip.values.row(order[i]);
  }
  clip.times = std::move(t);
  clip.values = std::move(v);
}

}  // namespace

int keyPose(core::Clip& clip, double t, const Eigen::VectorXf& x) {
  if (x.size() != clip.nChannels())
    throw InvalidInput("keyPose: x: expected " + std::to_string(clip.nChannels()) + " values, got " +
                       std::to_string(x.size()));
  if (!std::isfinite(t)) throw InvalidInput("keyPose: time: expected a finite number, got " + std::to_string(t));
  const int near = keyNear(clip, t, kKeyTimeTolerance);
  if (near >= 0) {
    clip.values.row(near) = x.transpose();
    updateTangents(clip);
    return near;
  }
  const int k = static_cast<int>(std::lower_bound(clip.times.begin(), clip.times.end(), t) - clip.times.begin());
  clip.times.insert(clip.times.begin() + k, t);
  Eigen::MatrixXf v(clip.nKeys(), clip.nChannels());
  if (k > 0) v.topRows(k) = clip.values.topRows(k);
  v.row(k) = x.transpose();
  if (clip.nKeys() - 1 - k > 0) v.bottomRows(clip.nKeys() - 1 - k) = clip.values.bottomRows(clip.nKeys() - 1 - k);
  clip.values = std::move(v);
  updateTangents(clip);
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
  updateTangents(clip);
}

int moveKey(core::Clip& clip, int k, double t) {
  if (k < 0 || k >= clip.nKeys())
    throw InvalidInput("moveKey: key: expected 0.." + std::to_string(clip.nKeys() - 1) + ", got " + std::to_string(k));
  if (!std::isfinite(t) || t < 0.0)
    throw InvalidInput("moveKey: time: expected a finite number of seconds >= 0, got " + core::describe(t));
  for (int j = 0; j < clip.nKeys(); ++j)
    if (j != k && std::abs(clip.times[j] - t) <= kKeyTimeTolerance)
      throw InvalidInput("moveKey: time " + core::describe(t) + ": key " + std::to_string(j) +
                         " is already there (move or delete it first)");
  clip.times[k] = t;
  std::vector<int> order(static_cast<std::size_t>(clip.nKeys()));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return clip.times[a] < clip.times[b]; });
  permuteKeys(clip, order);
  updateTangents(clip);
  return static_cast<int>(std::find(order.begin(), order.end(), k) - order.begin());
}

void setInterpolation(core::Clip& clip, core::Interpolation interpolation) {
  clip.interpolation = interpolation;
  updateTangents(clip);
}

std::optional<double> captureFrameRate(const core::Clip& clip) {
  if (clip.nKeys() < 3) return std::nullopt;
  std::vector<double> d(static_cast<std::size_t>(clip.nKeys() - 1));
  for (int k = 0; k + 1 < clip.nKeys(); ++k) d[k] = clip.times[k + 1] - clip.times[k];
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  const double median = d[d.size() / 2];
  if (!(median > 0.0)) return std::nullopt;
  const double rate = 1.0 / median;
  for (double r : kClipFrameRates)
    if (std::abs(rate - r) <= 0.02 * r) return r;
  return std::nullopt;
}

std::optional<Eigen::VectorXf> TimelineClip::sample(double t) const {
  if (keys.nKeys() == 0) return std::nullopt;
  Eigen::VectorXf x = keys.sample(t);
  layer.addTo(t, fps, x);
  return x;
}

double TimelineClip::snap(double t) const { return std::round(t * fps) / fps; }

core::Clip TimelineClip::baked() const {
  core::Clip c = keys;
  if (layer.empty()) return c;
  for (int k = 0; k < c.nKeys(); ++k) {
    Eigen::VectorXf x = c.values.row(k).transpose();
    layer.addTo(c.times[k], fps, x);
    c.values.row(k) = x.transpose();
  }
  updateTangents(c);
  return c;
}

TimelineClip importedClip(core::Clip controlClip, core::SkeletalClip skeletal, const core::RigRules* rules) {
  TimelineClip t;
  if (controlClip.nKeys() == 0 && rules) {  // joints only: a keyless clip over the controls
    const std::string name = controlClip.name;
    controlClip = core::Clip();
    controlClip.name = name;
    controlClip.channels = rules->controls;
    controlClip.values.resize(0, static_cast<Eigen::Index>(rules->controls.size()));
  }
  const std::optional<double> rate = captureFrameRate(controlClip);
  const std::optional<double> jointRate =
      skeletal.tracks.empty() ? std::nullopt : captureFrameRate(skeletal.tracks.front().keys);
  t.fps = rate.value_or(jointRate.value_or(kDefaultClipFps));
  t.dense = rate.has_value() && controlClip.nKeys() >= 10;
  t.length = controlClip.endTime();
  if (!skeletal.tracks.empty()) t.length = std::max(t.length, skeletal.endTime());
  t.keys = std::move(controlClip);
  t.skeletal = std::move(skeletal);
  return t;
}

TimelineClip newClip(const core::RigRules& rules, const std::string& name, double length, double fps) {
  if (!std::isfinite(length) || length <= 0.0)
    throw InvalidInput("new clip: length: expected a finite number of seconds > 0, got " + core::describe(length));
  if (std::find(std::begin(kClipFrameRates), std::end(kClipFrameRates), fps) == std::end(kClipFrameRates))
    throw InvalidInput("new clip: frame rate: expected one of 24, 25, 30, 48, 50, 60, 120, 240, got " +
                       core::describe(fps));
  TimelineClip t;
  t.keys.name = name;
  t.keys.channels = rules.controls;
  t.keys.values.resize(0, static_cast<Eigen::Index>(rules.controls.size()));
  t.length = length;
  t.fps = fps;
  return t;
}

}  // namespace fplay::app
