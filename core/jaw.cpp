// jaw.cpp — jaw parameters, the jaw transform T(x) and its linear blend skinning (formulas in jaw.h).
#include "core/jaw.h"

#include "core/error.h"
#include "core/text.h"

namespace fplay::core {

namespace {
float controlValue(const Eigen::VectorXf& x, int c, const char* what) {
  if (c < 0) return 0.0f;
  if (c >= x.size())
    throw InvalidInput(std::string("jawParameters: ") + what + " " + std::to_string(c) + ": expected < " +
                       std::to_string(x.size()) + " (the number of control values), got " + std::to_string(c));
  return x[c];
}
}  // namespace

Eigen::Vector3f jawParameters(const JawRig& jaw, const Eigen::VectorXf& x) {
  const float open = controlValue(x, jaw.openControl, "openControl");
  const float side = controlValue(x, jaw.leftControl, "leftControl") - controlValue(x, jaw.rightControl, "rightControl");
  const float fwd = controlValue(x, jaw.forwardControl, "forwardControl");
  return Eigen::Vector3f(open, side, fwd);
}

bool isJawJointName(const std::string& name) {
  const std::string lower = toLower(name);
  return lower.find("jaw") != std::string::npos && lower.find("root") == std::string::npos;
}

Eigen::Affine3f jawTransform(const JawRig& jaw, const Eigen::Vector3f& params) {
  // Rot(pivot, a, θ) = Translate(pivot) · R(a, θ) · Translate(-pivot).
  auto rotAbout = [&](const Eigen::Vector3f& axis, float angle) {
    Eigen::Affine3f r = Eigen::Affine3f::Identity();
    r.translate(jaw.pivot);
    r.rotate(Eigen::AngleAxisf(angle, axis.normalized()));
    r.translate(-jaw.pivot);
    return r;
  };
  Eigen::Affine3f t = Eigen::Affine3f::Identity();
  t.translate(params[2] * jaw.forwardDistance * jaw.forwardDir);
  return t * rotAbout(jaw.sideAxis, params[1] * jaw.sideAngle) * rotAbout(jaw.openAxis, params[0] * jaw.openAngle);
}

void applyJawLbs(const JawRig& jaw, const Eigen::VectorXf& x, Positions& P) {
  if (!jaw.present) return;
  const Eigen::Index V = P.rows();
  if (jaw.skinWeights.size() != V)
    throw InvalidInput("applyJawLbs: skin weights: expected " + std::to_string(V) + " values (one per vertex), got " +
                       std::to_string(jaw.skinWeights.size()));
  const Eigen::Affine3f T = jawTransform(jaw, jawParameters(jaw, x));
  const Eigen::Matrix3f L = T.linear();
  const Eigen::Vector3f tr = T.translation();
  if (L.isIdentity(0.0f) && tr.isZero(0.0f)) return;
  // p' = (1 - s) p + s T p = p + s (T p - p)
#pragma omp parallel for schedule(static) if (V > 16384)
  for (Eigen::Index v = 0; v < V; ++v) {
    const float s = jaw.skinWeights[v];
    if (s == 0.0f) continue;
    const Eigen::Vector3f p = P.row(v).transpose();
    P.row(v) = (p + s * (L * p + tr - p)).transpose();
  }
}

}  // namespace fplay::core
