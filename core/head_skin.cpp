// head_skin.cpp — the generated head / eye skeleton and Live Link's head and eye rotation tracks (head_skin.h).
#include "core/head_skin.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/finite.h"
#include "core/text.h"

namespace fplay::core {

Eigen::Vector3f sphereCentre(const Positions& n, const std::vector<int>& vertices, const std::string& where) {
  if (vertices.size() < 4)
    throw InvalidInput(where + ": sphere fit: expected at least 4 vertices, got " + std::to_string(vertices.size()));
  // |p|² = 2 c·p + k, k = r² − |c|²: one linear least-squares row per vertex, unknowns (c, k).
  Eigen::MatrixXd A(static_cast<Eigen::Index>(vertices.size()), 4);
  Eigen::VectorXd b(A.rows());
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const int v = vertices[i];
    if (v < 0 || v >= n.rows())
      throw InvalidInput(where + ": sphere fit: vertex " + std::to_string(v) + " out of range [0, " +
                         std::to_string(n.rows()) + ")");
    const Eigen::Vector3d p = n.row(v).transpose().cast<double>();
    const auto r = static_cast<Eigen::Index>(i);
    A.row(r) << 2.0 * p.x(), 2.0 * p.y(), 2.0 * p.z(), 1.0;
    b(r) = p.squaredNorm();
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  if (qr.rank() < 4)
    throw InvalidInput(where + ": sphere fit: the " + std::to_string(vertices.size()) +
                       " vertices lie on a plane (no sphere through them)");
  const Eigen::Vector4d x = qr.solve(b);
  return x.head<3>().cast<float>();
}

namespace {

double smoothstep(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * (3.0 - 2.0 * u);
}

}  // namespace

Skin makeHeadSkin(const Rig& rig, const EyeVertices& leftEye, const EyeVertices& rightEye, const std::string& where) {
  const std::string hw = where + ": head skin";
  if (rig.skin.present())
    throw InvalidInput(hw + ": rig " + quoted(rig.name) + " already has a skin (" + quoted(rig.skin.name) + ")");
  if (leftEye.all.empty() || rightEye.all.empty())
    throw InvalidInput(hw + ": expected vertices for both eyes, got " + std::to_string(leftEye.all.size()) +
                       " (left) and " + std::to_string(rightEye.all.size()) + " (right)");
  const Eigen::Vector3f cL = sphereCentre(rig.n, leftEye.shell, hw + ": left eye");
  const Eigen::Vector3f cR = sphereCentre(rig.n, rightEye.shell, hw + ": right eye");
  const float d = (cL - cR).norm();
  if (!(d > 0.0f) || !std::isfinite(d))
    throw InvalidInput(hw + ": the eye centres coincide (interocular distance " + describe(d) + ")");
  const Eigen::Vector3f q = 0.5f * (cL + cR) + d * Eigen::Vector3f(0.0f, -1.45f, -1.4f);

  Skin skin;
  skin.name = "head";
  std::vector<Eigen::Vector3f> world;  // each node's rest position
  auto addNode = [&](const std::string& name, int parent, const Eigen::Vector3f& at) {
    SkinNode sn;
    sn.name = name;
    sn.parent = parent;
    sn.rest.t = parent >= 0 ? Eigen::Vector3f(at - world[static_cast<std::size_t>(parent)]) : at;
    skin.nodes.push_back(sn);
    world.push_back(at);
    skin.joints.push_back(static_cast<int>(skin.nodes.size()) - 1);
    Eigen::Matrix4f ibm = Eigen::Matrix4f::Identity();
    ibm.block<3, 1>(0, 3) = -at;
    skin.inverseBind.push_back(ibm);
    return static_cast<int>(skin.nodes.size()) - 1;
  };
  const int root = addNode("root", -1, Eigen::Vector3f::Zero());
  const int head = addNode("head", root, q);
  const int jaw = rig.jaw.present ? addNode("jaw", head, rig.jaw.pivot) : -1;
  const int eyeL = addNode("eye_L", head, cL);
  const int eyeR = addNode("eye_R", head, cR);

  const Eigen::Index V = rig.nVertices();
  skin.vertexJoints = JointIndices::Zero(V, 4);
  skin.vertexWeights = JointWeights::Zero(V, 4);
  std::vector<int> eyeOf(static_cast<std::size_t>(V), -1);
  for (const auto& [eye, joint] : {std::pair<const EyeVertices*, int>{&leftEye, eyeL}, {&rightEye, eyeR}})
    for (const int v : eye->all) {
      if (v < 0 || v >= V)
        throw InvalidInput(hw + ": eye vertex " + std::to_string(v) + " out of range [0, " + std::to_string(V) + ")");
      eyeOf[static_cast<std::size_t>(v)] = joint;
    }
  const double y0 = double(q.y()) - 1.0 * double(d), band = 0.55 * double(d);
  for (Eigen::Index v = 0; v < V; ++v) {
    const int e = eyeOf[static_cast<std::size_t>(v)];
    if (e >= 0) {
      skin.vertexJoints(v, 0) = e;
      skin.vertexWeights(v, 0) = 1.0f;
      continue;
    }
    const float s = rig.jaw.present ? rig.jaw.skinWeights(v) : 0.0f;
    const float h = std::max(static_cast<float>(smoothstep((double(rig.n(v, 1)) - y0) / band)), s);
    skin.vertexJoints.row(v) << root, head, jaw >= 0 ? jaw : 0, 0;
    skin.vertexWeights.row(v) << 1.0f - h, h - s, s, 0.0f;
  }
  skin.validate(V, hw);
  return skin;
}

HeadEyeJoints headEyeJoints(const Skin& skin) {
  HeadEyeJoints j;
  for (std::size_t i = 0; i < skin.nodes.size(); ++i) {
    const std::string n = toLower(skin.nodes[i].name);
    const int k = static_cast<int>(i);
    if (n == "head" && j.head < 0) j.head = k;
    if ((n == "eye_l" || n == "lefteye" || n == "eyeleft" || n == "eye.l") && j.leftEye < 0) j.leftEye = k;
    if ((n == "eye_r" || n == "righteye" || n == "eyeright" || n == "eye.r") && j.rightEye < 0) j.rightEye = k;
  }
  return j;
}

SkeletalClip headEyeTracks(const Clip& clip, const Skin& skin, std::vector<std::string>* used) {
  SkeletalClip sc;
  sc.name = clip.name;
  if (!skin.present() || clip.nKeys() == 0) return sc;
  const HeadEyeJoints joints = headEyeJoints(skin);
  const std::pair<const char*, int> groups[] = {
      {"head", joints.head}, {"lefteye", joints.leftEye}, {"righteye", joints.rightEye}};
  for (const auto& [prefix, node] : groups) {
    if (node < 0) continue;
    int ch[3] = {-1, -1, -1};  // yaw, pitch, roll
    const char* axes[3] = {"yaw", "pitch", "roll"};
    for (int c = 0; c < clip.nChannels(); ++c)
      for (int a = 0; a < 3; ++a)
        if (toLower(clip.channels[static_cast<std::size_t>(c)]) == std::string(prefix) + axes[a]) ch[a] = c;
    if (ch[0] < 0 && ch[1] < 0 && ch[2] < 0) continue;
    NodeTrack tr;
    tr.node = node;
    tr.path = NodePath::Rotation;
    Clip& k = tr.keys;
    k.name = clip.name;
    k.channels = {"x", "y", "z", "w"};
    k.times = clip.times;
    k.interpolation = clip.interpolation == Interpolation::Step ? Interpolation::Step : Interpolation::Linear;
    k.values.resize(clip.nKeys(), 4);
    const Eigen::Quaternionf rest = skin.nodes[static_cast<std::size_t>(node)].rest.r;
    for (int e = 0; e < clip.nKeys(); ++e) {
      float a[3];
      for (int i = 0; i < 3; ++i) a[i] = ch[i] >= 0 ? clip.values(e, ch[i]) : 0.0f;
      const Eigen::Quaternionf r = (rest * Eigen::AngleAxisf(a[0], Eigen::Vector3f::UnitY()) *
                                    Eigen::AngleAxisf(a[1], Eigen::Vector3f::UnitX()) *
                                    Eigen::AngleAxisf(a[2], Eigen::Vector3f::UnitZ()))
                                       .normalized();
      k.values.row(e) << r.x(), r.y(), r.z(), r.w();
    }
    for (int i = 0; i < 3; ++i)
      if (ch[i] >= 0 && used) used->push_back(clip.channels[static_cast<std::size_t>(ch[i])]);
    sc.tracks.push_back(std::move(tr));
  }
  return sc;
}

Eigen::Vector3f liveLinkAngles(const Eigen::Quaternionf& rest, const Eigen::Quaternionf& r) {
  const Eigen::Matrix3f R = (rest.conjugate() * r).normalized().toRotationMatrix();
  const float pitch = std::asin(std::clamp(-R(1, 2), -1.0f, 1.0f));
  return {std::atan2(R(0, 2), R(2, 2)), pitch, std::atan2(R(1, 0), R(1, 1))};
}

Clip headEyeChannels(const SkeletalClip& clip, const Skin& skin, const std::vector<double>& times) {
  Clip out;
  out.name = clip.name;
  out.times = times;
  if (!skin.present()) return out;
  const HeadEyeJoints joints = headEyeJoints(skin);
  const std::pair<const char*, int> groups[] = {{"Head", joints.head}, {"LeftEye", joints.leftEye}, {"RightEye", joints.rightEye}};
  std::vector<int> turned;
  bool allStep = true;
  for (const auto& [prefix, node] : groups) {
    bool has = false;
    for (const NodeTrack& tr : clip.tracks)
      if (tr.node == node && tr.path == NodePath::Rotation) {
        has = true;
        allStep = allStep && tr.keys.interpolation == Interpolation::Step;
      }
    if (node < 0 || !has) continue;
    turned.push_back(node);
    for (const char* axis : {"Yaw", "Pitch", "Roll"}) out.channels.push_back(std::string(prefix) + axis);
  }
  out.interpolation = allStep && !turned.empty() ? Interpolation::Step : Interpolation::Linear;
  out.values = Eigen::MatrixXf::Zero(static_cast<Eigen::Index>(times.size()), out.nChannels());
  for (std::size_t e = 0; e < times.size(); ++e) {
    const SkinPose pose = sampleSkinPose(skin, clip, times[e]);
    for (std::size_t g = 0; g < turned.size(); ++g) {
      const auto n = static_cast<std::size_t>(turned[g]);
      out.values.block<1, 3>(static_cast<Eigen::Index>(e), static_cast<Eigen::Index>(3 * g)) =
          liveLinkAngles(skin.nodes[n].rest.r, pose[n].r).transpose();
    }
  }
  return out;
}

}  // namespace fplay::core
