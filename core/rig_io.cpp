// rig_io.cpp — loadRig / saveRig dispatch by path (rig_io.h): folder → OBJ folder, .glb/.gltf → glTF.
#include "core/rig_io.h"

#include <filesystem>

#include "core/error.h"
#include "core/file_io.h"
#include "core/gltf_io.h"
#include "core/obj_folder_io.h"

namespace fplay::core {

Rig loadRig(const std::string& path, const Progress& progress, const ReadLimits& limits) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(path, ec)) return loadObjFolder(path, progress);  // validates
  const std::string ext = fileExtension(path);
  if (ext == ".glb" || ext == ".gltf") return loadGltf(path, progress, limits);  // validates
  if (!fs::exists(path, ec)) throw FileError(path + ": cannot open: no such file or directory");
  throw FileError(path + ": unknown rig format " + (ext.empty() ? std::string("(no extension)") : "\"" + ext + "\"") +
                  ": expected a .glb or .gltf file or a folder of OBJs");
}

void saveRig(const Rig& rig, const std::string& path, const GltfWriteOptions& options) {
  const std::string ext = fileExtension(path);
  if (ext != ".glb" && ext != ".gltf")
    throw FileError(path + ": cannot save a rig as \"" + ext + "\": expected a .glb or .gltf path");
  saveGltf(rig, path, options);
}

}  // namespace fplay::core
