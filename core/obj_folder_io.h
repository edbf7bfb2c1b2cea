// obj_folder_io.h — a rig from a folder of Wavefront OBJs with identical topology (tinyobjloader), e.g. the
// ICT-FaceKit FaceXModel folder.
//
// Layout: the neutral is `generic_neutral_mesh.obj` (ICT), else `neutral.obj`, else the one OBJ whose name
// contains "neutral". Every other OBJ is a target (B column j = target_j − neutral, xyz interleaved), except
// `identityNNN.obj` files, which become IdentityBasis modes (I column k = identity_k − neutral). Targets are
// ordered by file name (case-insensitive), identities by their number. Rules: allPrimaryRules(target names).
// Vertices keep the OBJ's order (position indices define vertices; no de-duplication by UV). Polygons are
// fan-triangulated (quad a b c d → a b c, a c d). UVs are kept per vertex when every corner of a vertex has
// the same UV, else dropped (rig.uv has 0 rows). Each OBJ must have the neutral's vertex count (else FileError
// naming the OBJ, the expected and actual counts); target faces are not re-read (topology is the neutral's).
// Colours: when every face of the neutral has a material (usemtl + the .mtl beside it), rig.colors holds each
// vertex's Kd (the first face using it, in file order; ICT: face and head 0.6 grey, irises 0.2, teeth 0.8, gums and
// tongue red). options.dropMaterials removes those materials' faces and every vertex only they used (ICT's
// M_EyeOcclusion, M_EyeBlend, M_LacrimalFluid are translucent overlays that an opaque renderer would draw over the
// eyes); vertices keep their order. options.materialColors replaces materials' Kd (e.g. a skin tone for ICT's
// grey face), options.irises paints an iris and pupil on an eyeball material's front. An unknown material name is
// an InvalidInput listing the file's materials.
// Files are parsed in parallel (OpenMP); progress reports stage "import OBJ folder".
// Cost: O(total file bytes); ICT (157 OBJs x 26,719 vertices) loads in a few seconds on 2 cores.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "core/progress.h"
#include "core/rig.h"

namespace fplay::core {

/// True when `dir` looks like the ICT-FaceKit model folder (generic_neutral_mesh.obj present).
bool isIctFolder(const std::string& dir);

struct ObjFolderOptions {
  std::vector<std::string> dropMaterials;  ///< material names (usemtl) whose faces and vertices are left out
  /// (material name, linear RGB) pairs replacing that material's Kd as the colour of its vertices.
  std::vector<std::pair<std::string, Eigen::Vector3f>> materialColors;
  /// (eyeball material, iris RGB) pairs: the material's vertices within 30° of the +z pole seen from their
  /// centroid (the front, the face looking down +z) get the iris colour, within 11° black (the pupil). For eyeballs
  /// whose iris is a texture (ICT's sclera shell covers its iris mesh), so that an untextured render shows a gaze.
  std::vector<std::pair<std::string, Eigen::Vector3f>> irises;
  /// Materials whose vertices loadObjFolder returns in `groups` (one list per name, in the rig's vertex numbering;
  /// a vertex counts for the material of the first kept face using it): e.g. ICT's eyeballs for a head skin
  /// (head_skin.h). Needs every face to have a material, like the colours; an unknown name is an InvalidInput.
  std::vector<std::string> groupMaterials;
};

/// Loads an OBJ folder as described above (rig.name = the folder's name). Throws FileError for a missing folder,
/// no neutral, unreadable/unparsable OBJs or vertex-count mismatches; InvalidInput for non-finite coordinates.
Rig loadObjFolder(const std::string& dir, const Progress& progress = Progress(),
                  const ObjFolderOptions& options = ObjFolderOptions(),
                  std::vector<std::vector<int>>* groups = nullptr);

}  // namespace fplay::core
