// influence.cpp — importance, the active set S(t) and the influence tint (influence.h).
#include "core/influence.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "core/rig_rules.h"
#include "core/text.h"

namespace fplay::core {

namespace {
void checkSizes(const char* who, Eigen::Index C, const Eigen::VectorXd& x, const Eigen::VectorXd& lower,
                const Eigen::VectorXd& upper) {
  auto check = [&](const char* what, Eigen::Index n) {
    if (n != C)
      throw InvalidInput(std::string(who) + ": " + what + ": expected " + std::to_string(C) +
                         " values (one per control), got " + std::to_string(n));
  };
  check("x", x.size());
  check("lower", lower.size());
  check("upper", upper.size());
}
}  // namespace

Eigen::VectorXd importance(const HandleModel& model, int handle, const Eigen::VectorXd& x, const Eigen::VectorXd& lower,
                           const Eigen::VectorXd& upper, const std::vector<char>& candidates) {
  const Eigen::Index C = x.size();
  checkSizes("importance", static_cast<Eigen::Index>(candidates.size()), x, lower, upper);
  if (handle < 0 || handle >= model.nHandles())
    throw InvalidInput("importance: handle: expected 0.." + std::to_string(model.nHandles() - 1) + ", got " +
                       std::to_string(handle));
  Eigen::VectorXd c = Eigen::VectorXd::Zero(C);
  Eigen::VectorXd xi = x;
  for (Eigen::Index i = 0; i < C; ++i) {
    if (!candidates[static_cast<std::size_t>(i)]) continue;
    xi[i] = upper[i];
    const Eigen::Vector3d hi = model.positions(xi).segment<3>(3 * handle);
    xi[i] = lower[i];
    const Eigen::Vector3d lo = model.positions(xi).segment<3>(3 * handle);
    xi[i] = x[i];
    c[i] = (hi - lo).norm();
  }
  return c;
}

std::vector<int> influenceSet(const Eigen::VectorXd& c, double t, double minFraction) {
  if (!(std::isfinite(t) && t >= 0.0 && t <= 1.0)) throw InvalidInput("influenceSet: t: expected a value in [0, 1], got " + describe(t));
  if (!(std::isfinite(minFraction) && minFraction >= 0.0 && minFraction <= 1.0))
    throw InvalidInput("influenceSet: minFraction: expected a value in [0, 1], got " + describe(minFraction));
  for (Eigen::Index i = 0; i < c.size(); ++i)
    if (!std::isfinite(c[i]) || c[i] < 0)
      throw InvalidInput("influenceSet: c[" + std::to_string(i) + "]: expected a finite value >= 0, got " + describe(c[i]));
  const double cmax = c.size() > 0 ? c.maxCoeff() : 0.0;
  std::vector<int> S;
  if (!(cmax > 0.0)) return S;
  const double cut = cmax * std::max(1.0 - t, minFraction);
  for (Eigen::Index i = 0; i < c.size(); ++i)
    if (c[i] > 0.0 && c[i] >= cut) S.push_back(static_cast<int>(i));
  std::stable_sort(S.begin(), S.end(), [&](int a, int b) { return c[a] > c[b]; });
  return S;
}

Eigen::VectorXf influenceTint(const Rig& rig, const BlendshapeOperator& M, const Eigen::VectorXd& x,
                              const std::vector<int>& S, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  const Eigen::Index C = rig.nControls(), V = rig.nVertices();
  checkSizes("influenceTint", C, x, lower, upper);
  if (M.nRows() != 3 * V || M.nCols() != rig.nTargets())
    throw InvalidInput("influenceTint: operator '" + M.name() + "': expected " + std::to_string(3 * V) + " x " +
                       std::to_string(rig.nTargets()) + ", got " + std::to_string(M.nRows()) + " x " +
                       std::to_string(M.nCols()));
  Eigen::VectorXf hi = x.cast<float>(), lo = hi;
  for (int i : S) {
    if (i < 0 || i >= C)
      throw InvalidInput("influenceTint: S: control index expected 0.." + std::to_string(C - 1) + ", got " +
                         std::to_string(i));
    hi[i] = static_cast<float>(upper[i]);
    lo[i] = static_cast<float>(lower[i]);
  }
  const Eigen::VectorXf dw = activate(rig.rules, hi) - activate(rig.rules, lo);
  Eigen::VectorXf d(3 * V);
  M.apply(dw.data(), d.data());
  Eigen::VectorXf tint(V);
  for (Eigen::Index v = 0; v < V; ++v) tint[v] = d.segment<3>(3 * v).norm();
  const float m = V > 0 ? tint.maxCoeff() : 0.0f;
  if (m > 0.0f) tint /= m;
  return tint;
}

}  // namespace fplay::core
