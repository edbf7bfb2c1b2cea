// skin.h — a glTF skin (glTF 2.0 §3.7.3) kept with the rig and evaluated by linear blend skinning after the
// blendshapes and the jaw (docs/rig-model.md):
//
//   L_n(pose) = T(t_n) · R(q_n) · S(s_n)                 local matrix of skeleton node n
//   G_n       = G_parent(n) · L_n   (G_root = L_root)    its world matrix
//   K_j       = G_node(j) · IBM_j                        joint matrix j: bind space → world (3 x 4 affine)
//   o_v       = Σ_{k<4} w_vk K_{j_vk} p_v                (Σ_k w_vk = 1; a vertex whose weights are all 0 keeps p_v)
//
// Skin::nodes holds every joint and every ancestor of one (non-joint ancestors such as a Blender "Armature" node
// too), parents before children, so G_n needs no other node of the file. Per vertex the 4 strongest influences are
// kept (JOINTS_0/WEIGHTS_0, and JOINTS_1/WEIGHTS_1 when present), renormalized. The jaw joint of a FacePlay rig is
// JawRig (jaw.h), not a Skin: a Skin is kept for files whose skeleton does more (head and neck turns).
// A GPU kernel mirrors applySkinLbs with the same data: 4 joint indices + 4 weights per vertex (V x 4 each) and the
// J joint matrices of the frame as J x 12 floats (row-major 3 x 4), computed on the host by jointMatrices.
// Cost: jointMatrices O(nodes); applySkinLbs O(V), 4 multiply-adds of a 3 x 4 matrix per vertex.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "core/mesh_arrays.h"

namespace fplay::core {

/// Translation, rotation (unit quaternion) and scale of one node.
struct NodePose {
  Eigen::Vector3f t = Eigen::Vector3f::Zero();
  Eigen::Quaternionf r = Eigen::Quaternionf::Identity();
  Eigen::Vector3f s = Eigen::Vector3f::Ones();
  /// T(t) · R(r) · S(s).
  Eigen::Matrix4f matrix() const;
};

/// M = T(t) · R(r) · S(s) decomposed (the one TRS decomposition: the glTF reader's matrix nodes, the writer's mesh
/// node): t = M's last column, s = the column norms of the linear part L (s_x < 0 when det L < 0), R = L S⁻¹ (a
/// column of zero scale left as it is) as a unit quaternion. Exact when L's columns are orthogonal; `exact`, when
/// given, says whether R is a rotation within 1e-5 (RᵀR = I: false for a shear or a zero scale).
NodePose decomposeTrs(const Eigen::Matrix4d& M, bool* exact = nullptr);

/// One node of the skeleton: a joint or an ancestor of one.
struct SkinNode {
  std::string name;
  int parent = -1;  ///< index into Skin::nodes (smaller than this node's), -1 for a root
  NodePose rest;    ///< the file's TRS (a matrix node is decomposed; see gltf_read.cpp)
};

using JointIndices = Eigen::Matrix<int, Eigen::Dynamic, 4, Eigen::RowMajor>;    ///< V x 4, into Skin::joints
using JointWeights = Eigen::Matrix<float, Eigen::Dynamic, 4, Eigen::RowMajor>;  ///< V x 4
using JointMatrices = Eigen::Matrix<float, Eigen::Dynamic, 12, Eigen::RowMajor>;  ///< J x (3 x 4 row-major)
using SkinPose = std::vector<NodePose>;  ///< one per Skin::nodes

struct Skin {
  std::string name;
  std::vector<SkinNode> nodes;               ///< parents before children
  std::vector<int> joints;                   ///< J: index into nodes of each joint
  std::vector<Eigen::Matrix4f> inverseBind;  ///< J inverse bind matrices (identity when the file has none)
  JointIndices vertexJoints;                 ///< V x 4
  JointWeights vertexWeights;                ///< V x 4, rows sum to 1 or are all 0

  bool present() const { return !joints.empty(); }
  int nJoints() const { return static_cast<int>(joints.size()); }
  /// Index into nodes of the node with that exact name, or -1.
  int nodeIndex(const std::string& name) const;
  /// Throws InvalidInput naming `where` for a node whose parent is not an earlier node, a joint out of range, an
  /// inverse bind matrix per joint missing or not finite, weights not V x 4, negative, not finite or not summing to
  /// 1 (±1e-3), or a joint index out of [0, J).
  void validate(Eigen::Index V, const std::string& where) const;
};

/// Every node at its rest TRS.
SkinPose restPose(const Skin& skin);

/// K_j = G_node(j) · IBM_j for the pose (one NodePose per node), as J x 12. InvalidInput for a pose of another size.
void jointMatrices(const Skin& skin, const SkinPose& pose, JointMatrices& K);

/// o_v = Σ_k w_vk K_{j_vk} p_v in place (formula above). No-op without a skin. InvalidInput when P or K do not
/// match the skin (V rows, J matrices).
void applySkinLbs(const Skin& skin, const JointMatrices& K, Positions& P);

}  // namespace fplay::core
