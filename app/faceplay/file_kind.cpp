// file_kind.cpp — a path → what the player opens it as (file_kind.h).
#include "app/faceplay/file_kind.h"

#include <filesystem>

#include "core/error.h"
#include "core/file_io.h"
#include "core/gltf_io.h"
#include "core/text.h"

namespace fplay::app {

namespace fs = std::filesystem;

OpenTarget classifyFile(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw FileError(path + ": cannot open: no such file or folder");
  if (fs::is_directory(path, ec)) return {FileKind::Rig, path};
  const std::string ext = core::fileExtension(path);  // lower case
  if (ext == ".glb" || ext == ".gltf") return {core::isGltfClipFile(path) ? FileKind::Clip : FileKind::Rig, path};
  if (ext == ".obj") return {FileKind::Rig, fs::path(path).parent_path().string()};
  if (ext == ".hss") return {FileKind::Blob, path};
  if (ext == ".csv") return {FileKind::Clip, path};
  if (ext == ".json") return {FileKind::Pose, path};
  throw InvalidInput(path + ": open: expected a rig (.glb, .gltf, an OBJ folder or .obj), a blob (.hss), a clip "
                     "(.csv, a glTF clip file) or a pose (.json), got " + core::quoted(ext));
}

const std::vector<std::string>& extensionsOf(FileKind kind) {
  static const std::vector<std::string> rig = {".glb", ".gltf", ".obj"}, blob = {".hss"},
                                        clip = {".csv", ".glb", ".gltf"}, pose = {".json"};
  switch (kind) {
    case FileKind::Rig: return rig;
    case FileKind::Blob: return blob;
    case FileKind::Clip: return clip;
    case FileKind::Pose: return pose;
  }
  return rig;
}

}  // namespace fplay::app
