// rig.h — the blendshape rig model (the paper's eq. 1 and section 4.1).
//
//   o = LBS_jaw( n + B f(x) )
//
//   n     neutral positions, V x 3 (mesh units, e.g. cm for ICT)
//   B     delta blendshape matrix, 3V x T float32, column j = target j, rows xyz-interleaved per vertex
//         (row 3v+0 = x of vertex v, 3v+1 = y, 3v+2 = z), exactly the layout of eq. 1
//   x     primary controls (what the user animates), nControls() values, nominal range [0, 1]
//   f(x)  secondary activation (rig_rules.h): maps controls to all T target weights w
//   LBS   jaw joint, skin weights per vertex (JawRig, jaw.h)
//
// Targets are of three kinds (RigRules, rig_rules.h): Primary (weight = its control), InBetween (a hat function of its
// control around w0, Maya-style), Corrective (product of driver target weights). Identity modes (ICT's PCA
// identities) are kept separately from B: they shape the neutral of a character, not its expressions.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/clip.h"
#include "core/jaw.h"
#include "core/material.h"
#include "core/mesh_arrays.h"
#include "core/rig_rules.h"
#include "core/skeletal_clip.h"
#include "core/skin.h"

namespace fplay::core {

/// Identity basis (e.g. ICT's 100 PCA identity modes): neutral of a character = n + I·c.
struct IdentityBasis {
  std::vector<std::string> names;  ///< K mode names
  Eigen::MatrixXf I;               ///< 3V x K, same row layout as B
  int nModes() const { return static_cast<int>(names.size()); }
};

struct Rig {
  std::string name;
  Positions n;                 ///< neutral, V x 3
  Triangles triangles;         ///< F x 3
  TexCoords uv;                ///< V x 2, or 0 rows when absent
  /// V x 3 base colour per vertex (linear RGB in [0, 1]; glTF COLOR_0), or 0 rows when absent: the colours of the
  /// source's materials (an OBJ folder's usemtl groups: ICT's face, eyeballs, irises, teeth, gums). The player
  /// shades with them; without them it uses one skin colour.
  Colors colors;
  Eigen::MatrixXf B;           ///< 3V x T, column-major (one contiguous column per target)
  std::vector<std::string> targetNames;  ///< T names
  RigRules rules;
  JawRig jaw;
  IdentityBasis identity;
  std::vector<Clip> clips;
  bool synthetic = false;      ///< generated content (demo rig, facepack synth): reports must say so
  /// The rest pose x0 (nControls values; empty = all 0): a glTF file's default mesh weights. The player and the
  /// headless render start on it when no clip or pose is given; the writer stores f(x0) as the mesh weights.
  Eigen::VectorXf restPose;
  /// The file's world transform of the rig's mesh node. n and B are already in world space (gltf_read applies node
  /// transforms); the writer stores n and B in the node's space and this matrix on the node, so a re-export sits
  /// where the file had it. Identity for rigs not read from glTF. Affine, decomposable into TRS.
  Eigen::Matrix4f meshTransform = Eigen::Matrix4f::Identity();
  Skin skin;                                ///< a skeleton other than the jaw (skin.h): o = LBS_skin(LBS_jaw(...))
  std::vector<SkeletalClip> skeletalClips;  ///< its animations (skeletal_clip.h), named like their glTF animation
  /// The materials per triangle range (material.h): glTF materials of every primitive, drawn and written back.
  Surface surface;
  /// What the file held that FacePlay does not use, one line each ("mesh 2 primitive 0: mode LINES (only TRIANGLES
  /// is read)", "extension \"KHR_materials_sheen\" (not read; ignored)"): facepack info and the player list it.
  std::vector<std::string> unused;

  int nVertices() const { return static_cast<int>(n.rows()); }
  int nTriangles() const { return static_cast<int>(triangles.rows()); }
  int nTargets() const { return static_cast<int>(B.cols()); }
  int nControls() const { return rules.nControls(); }

  /// Index of the target / control with that exact name, or -1.
  int targetIndex(const std::string& name) const;
  int controlIndex(const std::string& name) const;

  /// Checks every invariant (sizes, index ranges, finiteness, rule well-formedness); throws InvalidInput naming
  /// `where` (usually the file name) and the offending element and value.
  void validate(const std::string& where) const;
};

/// Fraction of (vertex, target) pairs whose 3-vector delta has norm > eps: the density the paper quotes (~30%).
double blockDensity(const Eigen::MatrixXf& B, float eps = 1e-6f);

}  // namespace fplay::core
