// skin.cpp — skeleton poses, joint matrices and linear blend skinning (skin.h).
#include "core/skin.h"

#include <cmath>

#include "core/error.h"
#include "core/finite.h"
#include "core/text.h"

namespace fplay::core {

Eigen::Matrix4f NodePose::matrix() const {
  Eigen::Affine3f A = Eigen::Affine3f::Identity();
  A.translate(t);
  A.rotate(r.normalized());
  A.scale(s);
  return A.matrix();
}

NodePose decomposeTrs(const Eigen::Matrix4d& M, bool* exact) {
  NodePose p;
  p.t = M.block<3, 1>(0, 3).cast<float>();
  Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  Eigen::Vector3d s(R.col(0).norm(), R.col(1).norm(), R.col(2).norm());
  if (R.determinant() < 0) s.x() = -s.x();
  for (int c = 0; c < 3; ++c)
    if (s(c) != 0.0) R.col(c) /= s(c);
  if (exact) *exact = s.cwiseAbs().minCoeff() != 0.0 && (R.transpose() * R).isIdentity(1e-5);
  p.s = s.cast<float>();
  p.r = Eigen::Quaternionf(Eigen::Quaterniond(R).normalized().cast<float>());
  return p;
}

int Skin::nodeIndex(const std::string& n) const {
  for (std::size_t i = 0; i < nodes.size(); ++i)
    if (nodes[i].name == n) return static_cast<int>(i);
  return -1;
}

void Skin::validate(Eigen::Index V, const std::string& where) const {
  if (!present()) return;
  const std::string sw = where + ": skin " + core::quoted(name);
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const SkinNode& n = nodes[i];
    if (n.parent < -1 || n.parent >= static_cast<int>(i))
      throw InvalidInput(sw + ": node " + std::to_string(i) + " " + core::quoted(n.name) + ": parent " +
                         std::to_string(n.parent) + " is not an earlier node (expected -1.." + std::to_string(i) + ")");
    if (!allFinite(n.rest.t) || !allFinite(n.rest.r.coeffs()) || !allFinite(n.rest.s))
      throw InvalidInput(sw + ": node " + core::quoted(n.name) + ": expected a finite rest pose");
  }
  if (inverseBind.size() != joints.size())
    throw InvalidInput(sw + ": expected " + std::to_string(joints.size()) + " inverse bind matrices, got " +
                       std::to_string(inverseBind.size()));
  for (std::size_t j = 0; j < joints.size(); ++j) {
    if (joints[j] < 0 || joints[j] >= static_cast<int>(nodes.size()))
      throw InvalidInput(sw + ": joint " + std::to_string(j) + ": node " + std::to_string(joints[j]) +
                         " out of range [0, " + std::to_string(nodes.size()) + ")");
    if (!allFinite(inverseBind[j]))
      throw InvalidInput(sw + ": joint " + std::to_string(j) + ": inverse bind matrix is not finite");
  }
  if (vertexJoints.rows() != V || vertexWeights.rows() != V)
    throw InvalidInput(sw + ": expected joints and weights for " + std::to_string(V) + " vertices, got " +
                       std::to_string(vertexJoints.rows()) + " and " + std::to_string(vertexWeights.rows()));
  const int J = nJoints();
  for (Eigen::Index v = 0; v < V; ++v) {
    float sum = 0.0f;
    for (int k = 0; k < 4; ++k) {
      const float w = vertexWeights(v, k);
      if (!std::isfinite(w) || w < 0.0f)
        throw InvalidInput(sw + ": vertex " + std::to_string(v) + ": weight " + std::to_string(k) +
                           ": expected a finite value >= 0, got " + describe(w));
      if (vertexJoints(v, k) < 0 || vertexJoints(v, k) >= J)
        throw InvalidInput(sw + ": vertex " + std::to_string(v) + ": joint " + std::to_string(vertexJoints(v, k)) +
                           " out of range [0, " + std::to_string(J) + ")");
      sum += w;
    }
    if (sum != 0.0f && std::abs(sum - 1.0f) > 1e-3f)
      throw InvalidInput(sw + ": vertex " + std::to_string(v) + ": weights sum to " + describe(sum) +
                         ", expected 1 (or 0: not skinned)");
  }
}

SkinPose restPose(const Skin& skin) {
  SkinPose pose(skin.nodes.size());
  for (std::size_t i = 0; i < skin.nodes.size(); ++i) pose[i] = skin.nodes[i].rest;
  return pose;
}

void jointMatrices(const Skin& skin, const SkinPose& pose, JointMatrices& K) {
  if (pose.size() != skin.nodes.size())
    throw InvalidInput("jointMatrices: expected a pose of " + std::to_string(skin.nodes.size()) + " nodes, got " +
                       std::to_string(pose.size()));
  thread_local std::vector<Eigen::Matrix4f> G;  // per-frame scratch: no allocation once grown
  G.resize(skin.nodes.size());
  for (std::size_t i = 0; i < skin.nodes.size(); ++i) {
    const Eigen::Matrix4f local = pose[i].matrix();
    const int p = skin.nodes[i].parent;
    G[i] = p >= 0 ? Eigen::Matrix4f(G[static_cast<std::size_t>(p)] * local) : local;
  }
  K.resize(skin.nJoints(), 12);
  for (int j = 0; j < skin.nJoints(); ++j) {
    const Eigen::Matrix4f Kj = G[static_cast<std::size_t>(skin.joints[static_cast<std::size_t>(j)])] *
                               skin.inverseBind[static_cast<std::size_t>(j)];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) K(j, 4 * r + c) = Kj(r, c);
  }
}

void applySkinLbs(const Skin& skin, const JointMatrices& K, Positions& P) {
  if (!skin.present()) return;
  if (P.rows() != skin.vertexJoints.rows() || K.rows() != skin.nJoints())
    throw InvalidInput("applySkinLbs: expected " + std::to_string(skin.vertexJoints.rows()) + " positions and " +
                       std::to_string(skin.nJoints()) + " joint matrices, got " + std::to_string(P.rows()) + " and " +
                       std::to_string(K.rows()));
  const Eigen::Index V = P.rows();
#pragma omp parallel for schedule(static) if (V > 20000)
  for (Eigen::Index v = 0; v < V; ++v) {
    const float x = P(v, 0), y = P(v, 1), z = P(v, 2);
    float o[3] = {0.0f, 0.0f, 0.0f};
    float wsum = 0.0f;
    for (int k = 0; k < 4; ++k) {
      const float w = skin.vertexWeights(v, k);
      if (w == 0.0f) continue;
      const float* m = K.row(skin.vertexJoints(v, k)).data();
      for (int r = 0; r < 3; ++r) o[r] += w * (m[4 * r] * x + m[4 * r + 1] * y + m[4 * r + 2] * z + m[4 * r + 3]);
      wsum += w;
    }
    if (wsum == 0.0f) continue;
    P(v, 0) = o[0];
    P(v, 1) = o[1];
    P(v, 2) = o[2];
  }
}

}  // namespace fplay::core
