// rig_io.h — load and save a Rig by path: .glb / .gltf (gltf_io.h), a folder of OBJ targets (obj_folder_io.h).
#pragma once
#include <string>

#include "core/gltf_io.h"
#include "core/progress.h"
#include "core/rig.h"

namespace fplay::core {

/// Dispatches on the path: a directory → OBJ folder import; .glb/.gltf → glTF import. Validates the result.
/// Throws FileError / InvalidInput naming the file, the element and the value.
Rig loadRig(const std::string& path, const Progress& progress = Progress());

/// .glb or .gltf by extension (options: gltf_io.h, e.g. sparse targets); written atomically.
void saveRig(const Rig& rig, const std::string& path, const GltfWriteOptions& options = {});

}  // namespace fplay::core
