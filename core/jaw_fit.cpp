// jaw_fit.cpp — fit an LBS jaw hinge + skin weights to the jaw targets (method: jaw_fit.h; Kabsch/Procrustes,
// Kabsch 1976; results: docs/rig-format.md).
#include "core/jaw_fit.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/jaw.h"

namespace fplay::core {
namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

Vec3 nv(const Rig& rig, Eigen::Index v) { return rig.n.row(v).transpose().cast<double>(); }
Vec3 bv(const Eigen::MatrixXf& B, Eigen::Index j, Eigen::Index v) {
  return Vec3(B(3 * v, j), B(3 * v + 1, j), B(3 * v + 2, j));
}

/// The vertices whose displacement exceeds frac * max; empty when the target does not move.
std::vector<Eigen::Index> movingVertices(const Rig& rig, Eigen::Index j, float frac) {
  const Eigen::Index V = rig.nVertices();
  double maxMag = 0;
  for (Eigen::Index v = 0; v < V; ++v) maxMag = std::max(maxMag, bv(rig.B, j, v).norm());
  std::vector<Eigen::Index> M;
  if (maxMag <= 1e-9) return M;
  for (Eigen::Index v = 0; v < V; ++v)
    if (bv(rig.B, j, v).norm() > frac * maxMag) M.push_back(v);
  return M;
}

/// Kabsch: the rotation R minimizing Σ ‖R (p − cp) − (q − cq)‖² (proper rotation, det = +1).
Mat3 kabsch(const std::vector<Vec3>& p, const std::vector<Vec3>& q, const Vec3& cp, const Vec3& cq) {
  Mat3 H = Mat3::Zero();
  for (size_t i = 0; i < p.size(); ++i) H += (p[i] - cp) * (q[i] - cq).transpose();
  Eigen::JacobiSVD<Mat3> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 D = Mat3::Identity();
  D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixV() * D * svd.matrixU().transpose();
}

}  // namespace

JawFitReport fitJaw(Rig& rig, const JawFitOptions& options) {
  if (!(options.movingFraction > 0.0f && options.movingFraction < 1.0f))
    throw InvalidInput("fitJaw: movingFraction: expected a value in (0, 1), got " +
                       std::to_string(options.movingFraction));
  const int jOpen = rig.targetIndex("jawOpen");
  if (jOpen < 0) throw InvalidInput("fitJaw: rig " + rig.name + ": expected a target named jawOpen, found none");
  const int jLeft = rig.targetIndex("jawLeft"), jRight = rig.targetIndex("jawRight"),
            jFwd = rig.targetIndex("jawForward");
  const Eigen::Index V = rig.nVertices();
  auto controlOf = [&](int j) {
    if (j < 0) return -1;
    const TargetRule& r = rig.rules.targets[static_cast<size_t>(j)];
    return r.kind == TargetKind::Primary ? r.control : -1;
  };

  JawRig jaw;
  jaw.present = true;
  jaw.openControl = controlOf(jOpen);
  if (jaw.openControl < 0)
    throw InvalidInput("fitJaw: rig " + rig.name + ": target jawOpen: expected a primary target, got another kind");

  // ---- open hinge: Kabsch on the most-moving vertices, then the hinge line ----
  const auto Mo = movingVertices(rig, jOpen, options.movingFraction);
  if (Mo.size() < 3)
    throw InvalidInput("fitJaw: rig " + rig.name + ": target jawOpen: expected >= 3 moving vertices, got " +
                       std::to_string(Mo.size()));
  {
    std::vector<Vec3> p, q;
    Vec3 cp = Vec3::Zero(), cq = Vec3::Zero();
    for (auto v : Mo) {
      p.push_back(nv(rig, v));
      q.push_back(nv(rig, v) + bv(rig.B, jOpen, v));
      cp += p.back();
      cq += q.back();
    }
    cp /= static_cast<double>(p.size());
    cq /= static_cast<double>(q.size());
    const Mat3 R = kabsch(p, q, cp, cq);
    const Vec3 t = cq - R * cp;  // x -> R x + t
    Eigen::AngleAxisd aa(R);
    // (I − R) pivot = t, least squares; the pivot closest to cp along the (singular) hinge direction.
    const Mat3 A = Mat3::Identity() - R;
    // A has rank 2 (its null space is the axis): a relative threshold keeps the pseudo-inverse from dividing by
    // the rounding-level third singular value; then take the point of the line closest to cp.
    Eigen::JacobiSVD<Mat3> svdA(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
    svdA.setThreshold(1e-6);
    Vec3 pivot = cp + svdA.solve(t - A * cp);
    pivot -= (pivot - cp).dot(aa.axis()) * aa.axis();
    jaw.pivot = pivot.cast<float>();
    jaw.openAxis = aa.axis().cast<float>();
    jaw.openAngle = static_cast<float>(aa.angle());
  }

  // ---- side rotation: Procrustes about the fixed pivot (left: side = +1, right: side = −1) ----
  std::vector<std::pair<Vec3, double>> sides;  // (axis, angle) of a rotation by +side
  for (int j : {jLeft, jRight}) {
    if (j < 0) continue;
    const auto M = movingVertices(rig, j, options.movingFraction);
    if (M.size() < 3) continue;
    std::vector<Vec3> p, q;
    const Vec3 c = jaw.pivot.cast<double>();
    for (auto v : M) {
      p.push_back(nv(rig, v));
      q.push_back(nv(rig, v) + bv(rig.B, j, v));
    }
    Eigen::AngleAxisd aa(kabsch(p, q, c, c));
    sides.emplace_back(j == jLeft ? aa.axis() : Vec3(-aa.axis()), aa.angle());
  }
  if (!sides.empty()) {
    Vec3 axis = Vec3::Zero();
    double angle = 0;
    for (const auto& [a, ang] : sides) {
      axis += (a.dot(sides[0].first) < 0 ? -a : a);
      angle += (a.dot(sides[0].first) < 0 ? -ang : ang);
    }
    jaw.sideAxis = axis.normalized().cast<float>();
    jaw.sideAngle = static_cast<float>(angle / static_cast<double>(sides.size()));
    jaw.leftControl = controlOf(jLeft);
    jaw.rightControl = controlOf(jRight);
  }

  // ---- forward translation: mean displacement of the moving vertices ----
  if (jFwd >= 0) {
    const auto M = movingVertices(rig, jFwd, options.movingFraction);
    if (!M.empty()) {
      Vec3 mean = Vec3::Zero();
      for (auto v : M) mean += bv(rig.B, jFwd, v);
      mean /= static_cast<double>(M.size());
      if (mean.norm() > 1e-9) {
        jaw.forwardDir = mean.normalized().cast<float>();
        jaw.forwardDistance = static_cast<float>(mean.norm());
        jaw.forwardControl = controlOf(jFwd);
      }
    }
  }

  // ---- the fitted targets and their jaw parameters (open, side, fwd) at x = e_target ----
  struct Fitted {
    int target;
    Eigen::Vector3f params;
    const char* name;
  };
  std::vector<Fitted> fitted = {{jOpen, Eigen::Vector3f(1, 0, 0), "jawOpen"}};
  if (jaw.leftControl >= 0) fitted.push_back({jLeft, Eigen::Vector3f(0, 1, 0), "jawLeft"});
  if (jaw.rightControl >= 0) fitted.push_back({jRight, Eigen::Vector3f(0, -1, 0), "jawRight"});
  if (jaw.forwardControl >= 0) fitted.push_back({jFwd, Eigen::Vector3f(0, 0, 1), "jawForward"});

  // ---- skin weights: s_v = clamp(Σ_t <u_t, b_t> / Σ_t ‖u_t‖², 0, 1), u_t = T_t n_v − n_v ----
  std::vector<Eigen::Affine3f> Ts;
  for (const auto& f : fitted) Ts.push_back(jawTransform(jaw, f.params));
  jaw.skinWeights.resize(V);
  for (Eigen::Index v = 0; v < V; ++v) {
    const Eigen::Vector3f p = rig.n.row(v).transpose();
    double num = 0, den = 0;
    for (size_t k = 0; k < fitted.size(); ++k) {
      const Vec3 u = (Ts[k] * p - p).cast<double>();
      num += u.dot(bv(rig.B, fitted[k].target, v));
      den += u.squaredNorm();
    }
    jaw.skinWeights[v] = den > 1e-12 ? static_cast<float>(std::clamp(num / den, 0.0, 1.0)) : 0.0f;
  }

  // ---- residuals r = b − s (T n − n), errors before / after / rebuilt ----
  JawFitReport rep;
  rep.openAngle = jaw.openAngle;
  double sumB = 0, sumA = 0, sumR = 0;
  long long cnt = 0;
  Eigen::MatrixXf residual(rig.B.rows(), static_cast<Eigen::Index>(fitted.size()));
  for (size_t k = 0; k < fitted.size(); ++k) {
    rep.fittedTargets.push_back(fitted[k].name);
    const Eigen::Index j = fitted[k].target;
    for (Eigen::Index v = 0; v < V; ++v) {
      const Eigen::Vector3f p = rig.n.row(v).transpose();
      const Vec3 b = bv(rig.B, j, v);
      // LBS(n + r) = n + r + s (L (n + r) + t − n − r) = n + b  ⇔  (I + s (L − I)) r = b − s (T n − n).
      const double s = jaw.skinWeights[v];
      const Mat3 Mv = Mat3::Identity() + s * (Ts[k].linear().cast<double>() - Mat3::Identity());
      const Vec3 r = Mv.partialPivLu().solve(b - s * (Ts[k] * p - p).cast<double>());
      residual.block<3, 1>(3 * v, static_cast<Eigen::Index>(k)) = r.cast<float>();
    }
  }
  for (size_t k = 0; k < fitted.size(); ++k) {
    const Eigen::Index j = fitted[k].target;
    // Rebuilt: LBS(n + r) with the jaw at this target alone.
    Positions P = rig.n;
    for (Eigen::Index v = 0; v < V; ++v)
      for (int c = 0; c < 3; ++c) P(v, c) += residual(3 * v + c, static_cast<Eigen::Index>(k));
    const Eigen::Affine3f& T = Ts[k];
    for (Eigen::Index v = 0; v < V; ++v) {
      const Eigen::Vector3f p = P.row(v).transpose();
      P.row(v) = (p + jaw.skinWeights[v] * (T * p - p)).transpose();
    }
    for (Eigen::Index v = 0; v < V; ++v) {
      const Vec3 b = bv(rig.B, j, v);
      const double nb = b.norm();
      if (nb <= 1e-6) continue;
      const double na = residual.block<3, 1>(3 * v, static_cast<Eigen::Index>(k)).cast<double>().norm();
      const double nr = (P.row(v).transpose().cast<double>() - nv(rig, v) - b).norm();
      sumB += nb * nb;
      sumA += na * na;
      sumR += nr * nr;
      ++cnt;
      rep.maxBefore = std::max(rep.maxBefore, static_cast<float>(nb));
      rep.maxAfter = std::max(rep.maxAfter, static_cast<float>(na));
      rep.maxRebuilt = std::max(rep.maxRebuilt, static_cast<float>(nr));
    }
  }
  rep.nMoving = static_cast<int>(cnt);
  if (cnt > 0) {
    rep.rmsBefore = static_cast<float>(std::sqrt(sumB / static_cast<double>(cnt)));
    rep.rmsAfter = static_cast<float>(std::sqrt(sumA / static_cast<double>(cnt)));
    rep.rmsRebuilt = static_cast<float>(std::sqrt(sumR / static_cast<double>(cnt)));
  }
  jaw.fitRmsError = rep.rmsAfter;
  jaw.fitMaxError = rep.maxAfter;
  if (options.replaceTargets)
    for (size_t k = 0; k < fitted.size(); ++k) rig.B.col(fitted[k].target) = residual.col(static_cast<Eigen::Index>(k));
  rig.jaw = std::move(jaw);
  return rep;
}

}  // namespace fplay::core
