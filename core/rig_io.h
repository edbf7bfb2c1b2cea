// rig_io.h — load and save a Rig by path: .glb / .gltf (gltf_io.h), a folder of OBJ targets (obj_folder_io.h).
#pragma once
#include <string>

#include "core/bounded_read.h"
#include "core/gltf_io.h"
#include "core/progress.h"
#include "core/rig.h"

namespace fplay::core {

/// Dispatches on the path: a directory → OBJ folder import; .glb/.gltf → glTF import. Validates the result.
/// Throws FileError / InvalidInput naming the file, the element and the value. `limits` caps what a glTF may ask for
/// without storing it (gltf_io.h; an OBJ folder's sizes are paid for in bytes of its files).
Rig loadRig(const std::string& path, const Progress& progress = Progress(), const ReadLimits& limits = ReadLimits());

/// .glb or .gltf by extension (options: gltf_io.h, e.g. sparse targets); written atomically.
void saveRig(const Rig& rig, const std::string& path, const GltfWriteOptions& options = {});

}  // namespace fplay::core
