// offset_layer.cpp — eased offsets over a dense capture (offset_layer.h).
#include "app/faceplay/offset_layer.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/text.h"

namespace fplay::app {

float OffsetLayer::weight(const OffsetEdit& e, double t, double fps) {
  const double h = std::max(e.easeFrames, 1) / std::max(fps, 1e-6);
  const double u = 1.0 - std::abs(t - e.time) / h;
  if (u <= 0.0) return 0.0f;
  return static_cast<float>(u * u * (3.0 - 2.0 * u));
}

void OffsetLayer::addTo(double t, double fps, Eigen::VectorXf& x) const {
  for (const OffsetEdit& e : edits) {
    const float w = weight(e, t, fps);
    if (w > 0.0f) x += w * e.delta;
  }
}

int OffsetLayer::editNear(double t, double tolerance) const {
  int best = -1;
  double bestD = tolerance;
  for (std::size_t i = 0; i < edits.size(); ++i) {
    const double d = std::abs(edits[i].time - t);
    if (d <= bestD) {
      bestD = d;
      best = static_cast<int>(i);
    }
  }
  return best;
}

int OffsetLayer::offsetTo(double t, const Eigen::VectorXf& current, const Eigen::VectorXf& target, int easeFrames,
                          double tolerance) {
  if (current.size() != target.size())
    throw InvalidInput("offset layer: pose: expected " + std::to_string(current.size()) + " values, got " +
                       std::to_string(target.size()));
  if (easeFrames < 1) throw InvalidInput("offset layer: ease: expected >= 1 frame, got " + std::to_string(easeFrames));
  if (!std::isfinite(t)) throw InvalidInput("offset layer: time: expected a finite number, got " + core::describe(t));
  const Eigen::VectorXf d = target - current;
  const int i = editNear(t, tolerance);
  if (i >= 0) {
    OffsetEdit& e = edits[static_cast<std::size_t>(i)];
    if (e.delta.size() != d.size())
      throw InvalidInput("offset layer: edit " + std::to_string(i) + ": expected " + std::to_string(d.size()) +
                         " values, got " + std::to_string(e.delta.size()));
    e.delta += d;  // its weight at its own time is 1
    e.easeFrames = easeFrames;
    return i;
  }
  edits.push_back({t, easeFrames, d});
  return static_cast<int>(edits.size()) - 1;
}

}  // namespace fplay::app
