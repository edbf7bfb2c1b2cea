// offset_layer.h — the offset layer of a dense capture (a clip with a key at every frame, e.g. a Live Link Face
// take): editing such a clip at time t_i adds an offset δ_i that eases in and out over h_i seconds on either side,
// instead of rewriting one frame's key (a one-frame pop). The timeline shows the clip plus its layer:
//
//   x(t) = clip(t) + Σ_i δ_i · s(1 − |t − t_i| / h_i),     s(u) = 3u² − 2u³ for u in [0, 1], 0 for u < 0
//
// so at t_i the edit holds exactly and the weight falls smoothly (zero slope at both ends) to 0 at t_i ± h_i.
// h_i = easeFrames_i / fps of the clip. Cost: O(E · C) per sample for E edits of C controls.
#pragma once
#include <Eigen/Core>
#include <vector>

namespace fplay::app {

struct OffsetEdit {
  double time = 0.0;      ///< t_i, seconds
  int easeFrames = 10;    ///< the ramp on each side, in frames of the clip (h_i = easeFrames / fps), >= 1
  Eigen::VectorXf delta;  ///< δ_i, one value per control
};

struct OffsetLayer {
  std::vector<OffsetEdit> edits;  ///< in the order they were made
  bool empty() const { return edits.empty(); }
  /// The weight s(1 − |t − t_i| / h_i) of one edit at time t.
  static float weight(const OffsetEdit& e, double t, double fps);
  /// x += Σ_i δ_i w_i(t). x has one value per control (the size of every δ_i).
  void addTo(double t, double fps, Eigen::VectorXf& x) const;
  /// Makes the clip + layer equal `target` at t: δ = target − current is added to the edit at t (within
  /// `tolerance` seconds, its ease becomes easeFrames) or a new edit. `current` is clip(t) + layer(t). Throws
  /// InvalidInput for sizes that differ, easeFrames < 1 or a non-finite t. Returns the edit's index.
  int offsetTo(double t, const Eigen::VectorXf& current, const Eigen::VectorXf& target, int easeFrames,
               double tolerance);
  /// Index of the edit nearest to t within tolerance, or -1.
  int editNear(double t, double tolerance) const;
};

}  // namespace fplay::app
