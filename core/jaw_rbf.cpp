// jaw_rbf.cpp — training and evaluation of the jaw RBF (jaw_rbf.h).
#include "core/jaw_rbf.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"

namespace fplay::core {

void JawRbfOptions::validate(int nVertices) const {
  auto need2 = [](const char* field, int v) {
    if (v < 2) throw InvalidInput(std::string("JawRbfOptions: ") + field + ": expected >= 2, got " + std::to_string(v));
  };
  need2("openSamples", openSamples);
  need2("sideSamples", sideSamples);
  need2("forwardSamples", forwardSamples);
  if (vertex < -1 || vertex >= nVertices)
    throw InvalidInput("JawRbfOptions: vertex: expected -1 (automatic) or 0.." + std::to_string(nVertices - 1) +
                       ", got " + std::to_string(vertex));
}

JawRbf::JawRbf(const Rig& rig, const BlendshapeOperator& M, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
               const JawRbfOptions& options)
    : jaw_(&rig.jaw), lower_(lower), upper_(upper) {
  options.validate(rig.nVertices());
  const int C = rig.nControls(), V = rig.nVertices();
  if (lower.size() != C || upper.size() != C)
    throw InvalidInput("JawRbf: bounds: expected " + std::to_string(C) + " lower and upper values, got " +
                       std::to_string(lower.size()) + " and " + std::to_string(upper.size()));
  const JawRig& jaw = rig.jaw;
  if (!jaw.present) return;
  rest_ = lower;
  const int o = jaw.openControl, l = jaw.leftControl, r = jaw.rightControl, f = jaw.forwardControl;
  auto lo = [&](int c) { return c >= 0 ? lower[c] : 0.0; };
  auto hi = [&](int c) { return c >= 0 ? upper[c] : 0.0; };
  lo_ = Eigen::Vector3d(lo(o), lo(l) - hi(r), lo(f));
  hi_ = Eigen::Vector3d(hi(o), hi(l) - lo(r), hi(f));
  const Eigen::Vector3d p0(lo(o), lo(l) - lo(r), lo(f));  // the rest pose's parameters

  // The trained vertex: the one the jaw's extreme poses move most (skin weight times LBS displacement).
  vertex_ = options.vertex;
  if (vertex_ < 0) {
    std::vector<Eigen::Affine3f> extremes;
    for (int a = 0; a < 3; ++a)
      for (double e : {lo_[a], hi_[a]}) {
        Eigen::Vector3d p = p0;
        p[a] = e;
        if (p != p0) extremes.push_back(jawTransform(jaw, p.cast<float>()));
      }
    double best = 0.0;
    for (int v = 0; v < V; ++v) {
      const float s = jaw.skinWeights.size() == V ? jaw.skinWeights[v] : 0.0f;
      if (s <= 0.0f) continue;
      const Eigen::Vector3f nv = rig.n.row(v).transpose();
      double score = 0.0;
      for (const Eigen::Affine3f& T : extremes) score += s * (T * nv - nv).norm();
      if (score > best) {
        best = score;
        vertex_ = v;
      }
    }
    if (vertex_ < 0) return;  // the jaw moves nothing
  }
  model_ = HandleModel(rig, M, {vertex_});

  // Parameters that move the trained vertex (relative to the mesh size).
  const double diag = (rig.n.colwise().maxCoeff() - rig.n.colwise().minCoeff()).cast<double>().norm();
  const Eigen::Vector3d q0 = position(p0);
  for (int a = 0; a < 3; ++a) {
    if (!(hi_[a] > lo_[a])) continue;
    Eigen::Vector3d pl = p0, ph = p0;
    pl[a] = lo_[a];
    ph[a] = hi_[a];
    active_[static_cast<std::size_t>(a)] =
        (position(pl) - q0).norm() > 1e-7 * diag || (position(ph) - q0).norm() > 1e-7 * diag;
  }
  if (!active_[0] && !active_[1] && !active_[2]) return;
  const int n[3] = {active_[0] ? options.openSamples : 1, active_[1] ? options.sideSamples : 1,
                    active_[2] ? options.forwardSamples : 1};
  const int K = n[0] * n[1] * n[2];
  q_.resize(K, 3);
  p_.resize(K, 3);
  auto grid = [&](int a, int i) { return n[a] == 1 ? p0[a] : lo_[a] + (hi_[a] - lo_[a]) * i / (n[a] - 1); };
  int k = 0;
  for (int i = 0; i < n[0]; ++i)
    for (int j = 0; j < n[1]; ++j)
      for (int m = 0; m < n[2]; ++m, ++k) {
        const Eigen::Vector3d p(grid(0, i), grid(1, j), grid(2, m));
        p_.row(k) = p.transpose();
        q_.row(k) = position(p).transpose();
      }
  rbf_ = BiharmonicRbf(q_, p_);
}

void JawRbf::controlsOf(const Eigen::Vector3d& p, Eigen::VectorXd& x) const {
  if (!jaw_) return;
  const JawRig& jaw = *jaw_;
  if (x.size() != lower_.size())
    throw InvalidInput("JawRbf::controlsOf: x: expected " + std::to_string(lower_.size()) + " control values, got " +
                       std::to_string(x.size()));
  auto set = [&](int c, double v) {
    if (c >= 0) x[c] = std::clamp(v, lower_[c], upper_[c]);
  };
  set(jaw.openControl, p[0]);
  if (jaw.leftControl >= 0 && jaw.rightControl >= 0) {
    // Keep x's common part min(x_left, x_right): parameters equal to x's own leave x unchanged.
    const double common = std::min(x[jaw.leftControl], x[jaw.rightControl]);
    set(jaw.leftControl, common + std::max(p[1], 0.0));
    set(jaw.rightControl, common + std::max(-p[1], 0.0));
  } else {
    set(jaw.leftControl, p[1]);
    set(jaw.rightControl, -p[1]);
  }
  set(jaw.forwardControl, p[2]);
}

Eigen::Vector3d JawRbf::position(const Eigen::Vector3d& params) const {
  if (model_.nHandles() == 0) throw InvalidInput("JawRbf::position: the rig has no trained jaw vertex");
  Eigen::VectorXd x = rest_;
  controlsOf(params, x);
  return model_.positions(x);
}

Eigen::Vector3d JawRbf::predict(const Eigen::Vector3d& q) const {
  if (!trained()) throw InvalidInput("JawRbf::predict: the jaw RBF is not trained (the rig has no moving jaw)");
  return rbf_.evaluate(q);
}

Eigen::Vector3d JawRbf::solve(const Eigen::Vector3d& p0, const Eigen::Vector3d& displacement) const {
  const Eigen::Vector3d q0 = position(p0);
  Eigen::Vector3d p = p0 + predict(q0 + displacement) - predict(q0);
  for (int a = 0; a < 3; ++a) p[a] = active_[static_cast<std::size_t>(a)] ? std::clamp(p[a], lo_[a], hi_[a]) : p0[a];
  return p;
}

}  // namespace fplay::core
