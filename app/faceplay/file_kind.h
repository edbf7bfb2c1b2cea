// file_kind.h — what a file given to the player is, by its name (and, for glTF, its JSON): a dropped file or one
// picked in the file browser opens as the user expects.
//   .glb / .gltf  a rig, or a clip file (core::isGltfClipFile: extras.fplay.clipsOnly) → clip
//   a folder, .obj → a rig (an OBJ folder: the folder itself, or the folder holding the .obj)
//   .hss → blob     .csv → clip (Live Link Face)     .json → pose     .png → not opened (screenshots)
// Extensions compare case-insensitively.
#pragma once
#include <string>
#include <vector>

#include "core/enum_names.h"

namespace fplay::app {

enum class FileKind { Rig, Blob, Clip, Pose };
inline constexpr core::EnumName<FileKind> kFileKindNames[] = {
    {FileKind::Rig, "rig"}, {FileKind::Blob, "blob"}, {FileKind::Clip, "clip"}, {FileKind::Pose, "pose"}};

struct OpenTarget {
  FileKind kind = FileKind::Rig;
  std::string path;  ///< what to open: the path, or an .obj's folder
};

/// Throws FileError naming the path for a file that does not exist, and InvalidInput listing the types it opens
/// for any other extension.
OpenTarget classifyFile(const std::string& path);

/// The extensions (lower case, with the dot) a file of `kind` may have, for the file browser's filter; a rig also
/// accepts folders.
const std::vector<std::string>& extensionsOf(FileKind kind);

}  // namespace fplay::app
