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
// Files are parsed in parallel (OpenMP); progress reports stage "import OBJ folder".
// Cost: O(total file bytes); ICT (157 OBJs x 26,719 vertices) loads in a few seconds on 2 cores.
#pragma once
#include <string>

#include "core/progress.h"
#include "core/rig.h"

namespace fplay::core {

/// True when `dir` looks like the ICT-FaceKit model folder (generic_neutral_mesh.obj present).
bool isIctFolder(const std::string& dir);

/// Loads an OBJ folder as described above (rig.name = the folder's name). Throws FileError for a missing folder,
/// no neutral, unreadable/unparsable OBJs or vertex-count mismatches; InvalidInput for non-finite coordinates.
Rig loadObjFolder(const std::string& dir, const Progress& progress = Progress());

}  // namespace fplay::core
