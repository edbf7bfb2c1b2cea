// baseline_tuning.cpp — lossy baselines tuned to a target relative error (baseline_tuning.h).
#include "core/baseline_tuning.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "core/error.h"
#include "core/operator_registry.h"
#include "core/report.h"
#include "core/text.h"

namespace fplay::core {
namespace {

/// Every nonzero 3x1 block's ‖b‖_∞ (the drop criterion) with ‖b‖², sorted by ‖b‖_∞; prefix[i] = Σ_{<i} ‖b‖².
struct SortedBlocks {
  std::vector<float> norm;      ///< nb, increasing
  std::vector<double> prefix;   ///< nb + 1
};

SortedBlocks sortedBlocks(const Eigen::MatrixXf& B) {
  std::vector<std::pair<float, double>> b;
  for (Eigen::Index j = 0; j < B.cols(); ++j)
    for (Eigen::Index v = 0; v < B.rows() / 3; ++v) {
      const Eigen::Vector3f x = B.block<3, 1>(3 * v, j);
      const float a = x.cwiseAbs().maxCoeff();
      if (a > 0.0f) b.emplace_back(a, static_cast<double>(x.cast<double>().squaredNorm()));
    }
  std::sort(b.begin(), b.end(), [](const auto& l, const auto& r) { return l.first < r.first; });
  SortedBlocks s;
  s.norm.reserve(b.size());
  s.prefix.assign(b.size() + 1, 0.0);
  for (std::size_t i = 0; i < b.size(); ++i) {
    s.norm.push_back(b[i].first);
    s.prefix[i + 1] = s.prefix[i] + b[i].second;
  }
  return s;
}

/// Threshold dropping the first i sorted blocks (and their ties); 0 for i = 0.
float thresholdFor(const SortedBlocks& s, std::size_t i) { return i == 0 ? 0.0f : s.norm[i - 1]; }

/// Largest i with drop error sqrt(prefix[i]) / ‖B‖ <= e.
std::size_t dropIndexFor(const SortedBlocks& s, double e, double normB) {
  const double budget = e * e * normB * normB;
  return static_cast<std::size_t>(std::upper_bound(s.prefix.begin(), s.prefix.end(), budget) - s.prefix.begin()) - 1;
}

bool within(double e, double t, double tol) { return std::fabs(e - t) <= tol * t; }

TunedBaseline tuneVertexBlocks(Representation r, const Rig& rig, double t, double tol, double normB) {
  const SortedBlocks s = sortedBlocks(rig.B);
  TunedBaseline out;
  out.representation = r;
  out.target = t;
  OperatorOptions oo;
  auto measure = [&](std::size_t i) {
    oo.sparseEps = thresholdFor(s, i);
    out.op = makeOperator(r, rig, nullptr, oo);
    out.parameter = oo.sparseEps;
    out.relativeError = relativeErrorToDense(rig.B, *out.op);
    ++out.evaluations;
    return out.relativeError;
  };
  if (r == Representation::VBlock) {
    const std::size_t i = dropIndexFor(s, t, normB);
    measure(i);
    out.met = within(out.relativeError, t, tol);
    // Tolerance missed only when one block's weight is above tol·t (tiny rigs): the step is the quantum.
    out.quantized = !out.met && i < s.norm.size();
    return out;
  }
  // fp16: rounding r0 at eps = 0 adds (in squares, roughly) to the drop error.
  const double r0 = measure(0);
  if (r0 > t * (1 + tol)) return out;  // no threshold gets below the rounding error
  if (within(r0, t, tol)) {
    out.met = true;
    return out;
  }
  // e(lo) < t; the drop error alone at hi is > t (1 + tol), so e(hi) > t.
  std::size_t lo = 0, hi = std::min(s.norm.size(), dropIndexFor(s, t * (1 + tol), normB) + 1);
  std::size_t guess = dropIndexFor(s, std::sqrt(std::max(0.0, t * t - r0 * r0)), normB);
  guess = std::clamp(guess, lo, hi);
  for (int it = 0; it < 40; ++it) {
    const double e = measure(guess);
    if (within(e, t, tol)) {
      out.met = true;
      return out;
    }
    if (e < t)
      lo = guess;
    else
      hi = guess;
    if (hi - lo <= 1) break;
    guess = lo + (hi - lo) / 2;
  }
  measure(lo);  // the largest threshold found below the target
  out.met = within(out.relativeError, t, tol);
  out.quantized = !out.met;
  return out;
}

TunedBaseline tunePca(Representation r, const Rig& rig, double t, double tol) {
  TunedBaseline out;
  out.representation = r;
  out.target = t;
  OperatorOptions oo;
  auto measure = [&](double tau) {
    oo.pcaTau = static_cast<float>(tau);
    out.op = makeOperator(r, rig, nullptr, oo);
    out.parameter = tau;
    out.relativeError = relativeErrorToDense(rig.B, *out.op);
    ++out.evaluations;
    return out.relativeError;
  };
  if (r == Representation::Pca) {
    measure(t);
    out.met = within(out.relativeError, t, tol);
    out.quantized = !out.met;
    return out;
  }
  // local PCA: per-region τ gives overall e <= τ; find the largest τ with e <= t (1 + tol).
  double lo = t, hi = std::min(0.999, 2 * t);
  for (int it = 0; it < 4 && measure(hi) < t && hi < 0.999; ++it) lo = hi, hi = std::min(0.999, 2 * hi);
  double bestTau = lo;
  for (int it = 0; it < 10; ++it) {
    const double mid = std::sqrt(lo * hi);
    const double e = measure(mid);
    if (within(e, t, tol)) {
      out.met = true;
      return out;
    }
    if (e < t)
      lo = bestTau = mid;
    else
      hi = mid;
  }
  measure(bestTau);
  out.met = within(out.relativeError, t, tol);
  out.quantized = !out.met;
  return out;
}

}  // namespace

bool isTunable(Representation r) {
  return r == Representation::VBlock || r == Representation::VBlockFp16 || r == Representation::Pca ||
         r == Representation::LocalPca;
}

TunedBaseline tuneToRelativeError(Representation r, const Rig& rig, double target, double tolerance) {
  if (!isTunable(r))
    throw InvalidInput(std::string("tuneToRelativeError: representation \"") + representationName(r) +
                       "\": expected one of vblock, vblock-fp16, pca, local-pca (a lossy baseline with a parameter)");
  if (!(target > 0.0 && target < 1.0))
    throw InvalidInput("tuneToRelativeError: target: expected a relative error in (0, 1), got " + describe(target));
  if (!(tolerance > 0.0 && tolerance < 1.0))
    throw InvalidInput("tuneToRelativeError: tolerance: expected a value in (0, 1), got " + describe(tolerance));
  const double normB = rig.B.cast<double>().norm();
  if (!(normB > 0.0)) throw InvalidInput("tuneToRelativeError: B: expected a nonzero matrix, got ‖B‖_F = 0");
  if (r == Representation::VBlock || r == Representation::VBlockFp16)
    return tuneVertexBlocks(r, rig, target, tolerance, normB);
  return tunePca(r, rig, target, tolerance);
}

}  // namespace fplay::core
