// clip.cpp — sampling of STEP / LINEAR / CUBICSPLINE clips and their validation (clip.h).
// Mirrors glTF 2.0 §3.11 and Appendix C (interpolation): for t_k <= t < t_{k+1}, td = t_{k+1} - t_k,
// s = (t - t_k) / td:
//   STEP         v_k
//   LINEAR       (1 - s) v_k + s v_{k+1}
//   CUBICSPLINE  (2s³ - 3s² + 1) v_k + td (s³ - 2s² + s) b_k + (-2s³ + 3s²) v_{k+1} + td (s³ - s²) a_{k+1}
//                with b_k = outTangents(k), a_{k+1} = inTangents(k+1)
#include "core/clip.h"

#include <algorithm>
#include <cmath>
#include <unordered_set>

#include "core/error.h"
#include "core/finite.h"
#include "core/text.h"

namespace fplay::core {

Eigen::VectorXf Clip::sample(double t) const {
  const int K = nKeys(), C = nChannels();
  if (!std::isfinite(t)) throw InvalidInput("clip '" + name + "': sample time: expected a finite value, got " + describe(t));
  if (values.rows() != K || values.cols() != C)
    throw InvalidInput("clip '" + name + "': values: expected " + std::to_string(K) + " x " + std::to_string(C) + ", got " +
                       std::to_string(values.rows()) + " x " + std::to_string(values.cols()));
  if (K == 0) return Eigen::VectorXf::Zero(C);
  if (t <= times.front()) return values.row(0).transpose();
  if (t >= times.back()) return values.row(K - 1).transpose();
  // k: last key with times[k] <= t (so 0 <= k < K-1 here).
  const int k = static_cast<int>(std::upper_bound(times.begin(), times.end(), t) - times.begin()) - 1;
  const double td = times[k + 1] - times[k];
  const float s = static_cast<float>((t - times[k]) / td);
  switch (interpolation) {
    case Interpolation::Step:
      return values.row(k).transpose();
    case Interpolation::Linear:
      return ((1.0f - s) * values.row(k) + s * values.row(k + 1)).transpose();
    case Interpolation::CubicSpline: {
      if (inTangents.rows() != K || inTangents.cols() != C || outTangents.rows() != K || outTangents.cols() != C)
        throw InvalidInput("clip '" + name + "': CUBICSPLINE tangents: expected " + std::to_string(K) + " x " +
                           std::to_string(C) + " in and out tangents, got " + std::to_string(inTangents.rows()) + " x " +
                           std::to_string(inTangents.cols()) + " and " + std::to_string(outTangents.rows()) + " x " +
                           std::to_string(outTangents.cols()));
      const float s2 = s * s, s3 = s2 * s, tdf = static_cast<float>(td);
      const float h00 = 2 * s3 - 3 * s2 + 1, h10 = tdf * (s3 - 2 * s2 + s), h01 = -2 * s3 + 3 * s2, h11 = tdf * (s3 - s2);
      return (h00 * values.row(k) + h10 * outTangents.row(k) + h01 * values.row(k + 1) + h11 * inTangents.row(k + 1))
          .transpose();
    }
  }
  return values.row(k).transpose();
}

void Clip::validate(const std::string& where) const {
  const int K = nKeys(), C = nChannels();
  if (K == 0) throw InvalidInput(where + ": times: expected >= 1 key, got 0");
  if (C == 0) throw InvalidInput(where + ": channels: expected >= 1 channel, got 0");
  {
    std::unordered_set<std::string> seen;
    for (int c = 0; c < C; ++c) {
      if (channels[c].empty()) throw InvalidInput(where + ": channel " + std::to_string(c) + ": expected a name, got \"\"");
      if (!seen.insert(channels[c]).second)
        throw InvalidInput(where + ": channel " + std::to_string(c) + ": expected unique names, got duplicate '" +
                           channels[c] + "'");
    }
  }
  for (int k = 0; k < K; ++k) {
    if (!std::isfinite(times[k]))
      throw InvalidInput(where + ": key " + std::to_string(k) + ": time expected finite, got " + describe(times[k]));
    if (k > 0 && !(times[k] > times[k - 1]))
      throw InvalidInput(where + ": key " + std::to_string(k) + ": time expected strictly increasing (> " +
                         describe(times[k - 1]) + "), got " + describe(times[k]));
  }
  auto checkMatrix = [&](const Eigen::MatrixXf& m, const char* what) {
    if (m.rows() != K || m.cols() != C)
      throw InvalidInput(where + ": " + what + ": expected " + std::to_string(K) + " x " + std::to_string(C) +
                         " (keys x channels), got " + std::to_string(m.rows()) + " x " + std::to_string(m.cols()));
    if (allFinite(m)) return;
    for (int k = 0; k < K; ++k)
      for (int c = 0; c < C; ++c)
        if (!std::isfinite(m(k, c)))
          throw InvalidInput(where + ": " + what + ": expected finite values, got " + describe(m(k, c)) + " at key " +
                             std::to_string(k) + ", channel " + std::to_string(c) + " '" + channels[c] + "'");
  };
  checkMatrix(values, "values");
  if (interpolation == Interpolation::CubicSpline) {
    checkMatrix(inTangents, "inTangents");
    checkMatrix(outTangents, "outTangents");
  } else if (inTangents.size() != 0 || outTangents.size() != 0) {
    throw InvalidInput(where + ": tangents: expected none for " + enumName(kInterpolationNames, interpolation) +
                       " interpolation, got " +
                       std::to_string(inTangents.rows()) + " x " + std::to_string(inTangents.cols()) + " in-tangents");
  }
}

}  // namespace fplay::core
