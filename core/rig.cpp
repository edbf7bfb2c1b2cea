// rig.cpp — name lookup, invariant checks and block density of the rig model (rig.h).
#include "core/rig.h"

#include <cmath>
#include <unordered_set>

#include "core/error.h"
#include "core/finite.h"
#include "core/mesh_topology.h"
#include "core/rig_rules.h"
#include "core/text.h"

namespace fplay::core {

namespace {

const char* axisName(Eigen::Index r) { return r % 3 == 0 ? "x" : (r % 3 == 1 ? "y" : "z"); }

/// Throws naming the first non-finite entry of a V x 3 (row = vertex) array.
template <class M>
void requireFiniteRows(const M& m, const std::string& where, const char* what) {
  if (allFinite(m)) return;
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index c = 0; c < m.cols(); ++c)
      if (!std::isfinite(m(i, c)))
        throw InvalidInput(where + ": " + what + ": expected finite values, got " + describe(m(i, c)) + " at vertex " +
                           std::to_string(i) + " component " + std::to_string(c));
}

}  // namespace

int Rig::targetIndex(const std::string& name) const {
  for (std::size_t j = 0; j < targetNames.size(); ++j)
    if (targetNames[j] == name) return static_cast<int>(j);
  return -1;
}

int Rig::controlIndex(const std::string& name) const { return rules.controlIndex(name); }

void Rig::validate(const std::string& where) const {
  const Eigen::Index V = n.rows();
  if (V == 0) throw InvalidInput(where + ": neutral: expected >= 1 vertex, got 0");
  requireFiniteRows(n, where, "neutral");

  requireTriangleIndices(triangles, V, where);

  // UVs.
  if (uv.rows() != 0) {
    if (uv.rows() != V)
      throw InvalidInput(where + ": uv: expected 0 or " + std::to_string(V) + " rows (one per vertex), got " +
                         std::to_string(uv.rows()));
    requireFiniteRows(uv, where, "uv");
  }
  if (colors.rows() != 0) {
    if (colors.rows() != V)
      throw InvalidInput(where + ": colors: expected 0 or " + std::to_string(V) + " rows (one per vertex), got " +
                         std::to_string(colors.rows()));
    requireFiniteRows(colors, where, "colors");
    for (Eigen::Index v = 0; v < V; ++v)
      for (int c = 0; c < 3; ++c)
        if (colors(v, c) < 0.0f || colors(v, c) > 1.0f)
          throw InvalidInput(where + ": colors: expected values in [0, 1], got " + describe(colors(v, c)) +
                             " at vertex " + std::to_string(v));
  }

  // B and target names.
  if (B.rows() != 3 * V)
    throw InvalidInput(where + ": B: expected 3V = " + std::to_string(3 * V) + " rows, got " + std::to_string(B.rows()));
  const Eigen::Index T = B.cols();
  if (static_cast<Eigen::Index>(targetNames.size()) != T)
    throw InvalidInput(where + ": targetNames: expected " + std::to_string(T) + " names (one per column of B), got " +
                       std::to_string(targetNames.size()));
  if (!allFinite(B)) {
    for (Eigen::Index j = 0; j < T; ++j)
      for (Eigen::Index r = 0; r < B.rows(); ++r)
        if (!std::isfinite(B(r, j)))
          throw InvalidInput(where + ": target " + std::to_string(j) + " '" + targetNames[j] +
                             "': expected finite deltas, got " + describe(B(r, j)) + " at vertex " +
                             std::to_string(r / 3) + " " + axisName(r));
  }
  {
    std::unordered_set<std::string> seen;
    for (Eigen::Index j = 0; j < T; ++j) {
      if (targetNames[j].empty()) throw InvalidInput(where + ": target " + std::to_string(j) + ": expected a name, got \"\"");
      if (!seen.insert(targetNames[j]).second)
        throw InvalidInput(where + ": target " + std::to_string(j) + ": expected unique names, got duplicate '" +
                           targetNames[j] + "'");
    }
  }

  // Rules.
  if (rules.nTargets() != T)
    throw InvalidInput(where + ": rules: expected " + std::to_string(T) + " target rules (one per column of B), got " +
                       std::to_string(rules.nTargets()));
  validateRules(rules, targetNames, where);

  // Jaw.
  if (jaw.present) {
    if (jaw.skinWeights.size() != V)
      throw InvalidInput(where + ": jaw skin weights: expected " + std::to_string(V) + " values, got " +
                         std::to_string(jaw.skinWeights.size()));
    for (Eigen::Index v = 0; v < V; ++v) {
      const float s = jaw.skinWeights[v];
      if (!std::isfinite(s) || s < 0.0f || s > 1.0f)
        throw InvalidInput(where + ": jaw skin weight of vertex " + std::to_string(v) + ": expected a value in [0,1], got " +
                           describe(s));
    }
    if (!allFinite(jaw.pivot))
      throw InvalidInput(where + ": jaw pivot: expected finite values, got (" + describe(jaw.pivot.x()) + ", " +
                         describe(jaw.pivot.y()) + ", " + describe(jaw.pivot.z()) + ")");
    struct Dir {
      const char* name;
      const Eigen::Vector3f* d;
    };
    for (const Dir& d : {Dir{"openAxis", &jaw.openAxis}, Dir{"sideAxis", &jaw.sideAxis}, Dir{"forwardDir", &jaw.forwardDir}}) {
      const float len = d.d->norm();
      if (!std::isfinite(len) || std::abs(len - 1.0f) > 1e-3f)
        throw InvalidInput(where + ": jaw " + d.name + ": expected a unit vector, got length " + describe(len));
    }
    struct Scalar {
      const char* name;
      float v;
    };
    for (const Scalar& s : {Scalar{"openAngle", jaw.openAngle}, Scalar{"sideAngle", jaw.sideAngle},
                            Scalar{"forwardDistance", jaw.forwardDistance}})
      if (!std::isfinite(s.v)) throw InvalidInput(where + ": jaw " + s.name + ": expected a finite value, got " + describe(s.v));
    struct Ctl {
      const char* name;
      int c;
    };
    for (const Ctl& c : {Ctl{"openControl", jaw.openControl}, Ctl{"leftControl", jaw.leftControl},
                         Ctl{"rightControl", jaw.rightControl}, Ctl{"forwardControl", jaw.forwardControl}})
      if (c.c < -1 || c.c >= nControls())
        throw InvalidInput(where + ": jaw " + c.name + ": expected -1 or a control index 0.." +
                           std::to_string(nControls() - 1) + ", got " + std::to_string(c.c));
  }

  // Identity basis.
  if (identity.I.size() != 0 || !identity.names.empty()) {
    if (identity.I.rows() != 3 * V)
      throw InvalidInput(where + ": identity basis: expected 3V = " + std::to_string(3 * V) + " rows, got " +
                         std::to_string(identity.I.rows()));
    if (identity.I.cols() != static_cast<Eigen::Index>(identity.names.size()))
      throw InvalidInput(where + ": identity basis: expected " + std::to_string(identity.names.size()) +
                         " columns (one per mode name), got " + std::to_string(identity.I.cols()));
    if (!allFinite(identity.I)) {
      for (Eigen::Index k = 0; k < identity.I.cols(); ++k)
        for (Eigen::Index r = 0; r < identity.I.rows(); ++r)
          if (!std::isfinite(identity.I(r, k)))
            throw InvalidInput(where + ": identity mode " + std::to_string(k) + " '" + identity.names[k] +
                               "': expected finite values, got " + describe(identity.I(r, k)) + " at vertex " +
                               std::to_string(r / 3) + " " + axisName(r));
    }
  }

  // Clips: each is well-formed and each channel names a control.
  for (std::size_t i = 0; i < clips.size(); ++i) {
    const Clip& clip = clips[i];
    const std::string cw = where + ": clip " + std::to_string(i) + " '" + clip.name + "'";
    clip.validate(cw);
    for (int c = 0; c < clip.nChannels(); ++c)
      if (controlIndex(clip.channels[c]) < 0)
        throw InvalidInput(cw + ": channel " + std::to_string(c) + ": expected the name of a rig control, got '" +
                           clip.channels[c] + "'");
  }

  // Rest pose, skin and its clips.
  if (restPose.size() != 0) {
    if (restPose.size() != nControls())
      throw InvalidInput(where + ": rest pose: expected 0 or " + std::to_string(nControls()) +
                         " values (one per control), got " + std::to_string(restPose.size()));
    for (Eigen::Index c = 0; c < restPose.size(); ++c)
      if (!std::isfinite(restPose[c]))
        throw InvalidInput(where + ": rest pose: control " + std::to_string(c) + ": expected a finite value, got " +
                           describe(restPose[c]));
  }
  if (!allFinite(meshTransform)) throw InvalidInput(where + ": mesh transform: expected finite values");
  validateSurface(surface, V, triangles.rows(), uv.rows(), where);
  skin.validate(V, where);
  for (const SkeletalClip& sc : skeletalClips) {
    if (!skin.present())
      throw InvalidInput(where + ": skeletal clip " + quoted(sc.name) + ": the rig has no skin to animate");
    sc.validate(skin, where);
  }
}

double blockDensity(const Eigen::MatrixXf& B, float eps) {
  if (B.rows() % 3 != 0)
    throw InvalidInput("blockDensity: B: expected a multiple of 3 rows (3V), got " + std::to_string(B.rows()));
  const Eigen::Index V = B.rows() / 3, T = B.cols();
  if (V == 0 || T == 0) return 0.0;
  const float eps2 = eps * eps;
  long long nonzero = 0;
#pragma omp parallel for reduction(+ : nonzero) schedule(static)
  for (Eigen::Index j = 0; j < T; ++j) {
    const float* col = B.col(j).data();
    long long cnt = 0;
    for (Eigen::Index v = 0; v < V; ++v) {
      const float x = col[3 * v], y = col[3 * v + 1], z = col[3 * v + 2];
      cnt += (x * x + y * y + z * z > eps2) ? 1 : 0;
    }
    nonzero += cnt;
  }
  return static_cast<double>(nonzero) / (static_cast<double>(V) * static_cast<double>(T));
}

}  // namespace fplay::core
