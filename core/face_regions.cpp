// face_regions.cpp — keyword classification of targets and per-vertex region votes (face_regions.h).
#include "core/face_regions.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/error.h"
#include "core/text.h"

namespace fplay::core {

std::string toString(FaceRegion r) {
  switch (r) {
    case FaceRegion::Eyes: return "eyes";
    case FaceRegion::Nose: return "nose";
    case FaceRegion::Mouth: return "mouth";
    case FaceRegion::Rest: return "rest";
  }
  return "rest";
}

FaceRegion targetRegion(const std::string& targetName) {
  static const std::array<std::vector<std::string>, 3> keywords = {{
      {"eye", "brow", "blink", "squint", "wide", "pupil"},
      {"nose", "sneer"},
      {"mouth", "jaw", "lip", "cheek", "puff", "smile", "frown", "pucker", "funnel", "dimple", "press", "roll",
       "shrug", "stretch", "tongue"},
  }};
  const std::string lower = toLower(targetName);
  std::size_t best = std::string::npos;
  FaceRegion region = FaceRegion::Rest;
  for (int c = 0; c < 3; ++c)
    for (const auto& k : keywords[c]) {
      const std::size_t at = lower.find(k);
      if (at != std::string::npos && (best == std::string::npos || at < best)) {
        best = at;
        region = static_cast<FaceRegion>(c);
      }
    }
  return region;
}

std::vector<int> faceRegions(const Eigen::MatrixXf& B, const std::vector<std::string>& targetNames, float eps) {
  if (B.rows() % 3 != 0)
    throw InvalidInput("faceRegions: B: expected 3V rows (xyz per vertex), got " + std::to_string(B.rows()));
  if (static_cast<Eigen::Index>(targetNames.size()) != B.cols())
    throw InvalidInput("faceRegions: targetNames: expected " + std::to_string(B.cols()) + " names (one per column), got " +
                       std::to_string(targetNames.size()));
  if (!(eps >= 0.0f)) throw InvalidInput("faceRegions: eps: expected >= 0, got " + std::to_string(eps));
  const Eigen::Index nv = B.rows() / 3;
  Eigen::MatrixXd motion = Eigen::MatrixXd::Zero(nv, 3);
  for (Eigen::Index j = 0; j < B.cols(); ++j) {
    const FaceRegion c = targetRegion(targetNames[j]);
    if (c == FaceRegion::Rest) continue;
    double peak = 0;
    for (Eigen::Index v = 0; v < nv; ++v) peak = std::max(peak, static_cast<double>(B.block<3, 1>(3 * v, j).norm()));
    if (!(peak > eps)) continue;
    for (Eigen::Index v = 0; v < nv; ++v) {
      const double a = static_cast<double>(B.block<3, 1>(3 * v, j).norm());
      if (a > eps) motion(v, static_cast<int>(c)) = std::max(motion(v, static_cast<int>(c)), a / peak);
    }
  }
  std::vector<int> region(static_cast<std::size_t>(nv), static_cast<int>(FaceRegion::Rest));
  for (Eigen::Index v = 0; v < nv; ++v) {
    Eigen::Index c = 0;
    const double m = motion.row(v).maxCoeff(&c);
    if (m > 0.0) region[v] = static_cast<int>(c);
  }
  return region;
}

}  // namespace fplay::core
