// confined_path.h — references found inside a file (a glTF buffer or image uri, an OBJ `mtllib`, a path in a
// `--script` file) resolve inside the folder of that file, so a file from someone else cannot make FacePlay read or
// write anything else: the reference must be relative, must not climb out with "..", must not lead out through a
// symlink, and must not name a FIFO, a device or a socket. (What is then read goes through readFileBytes, which
// opens without blocking and reads regular files only, so the check cannot be raced into a hang.)
// Percent-decoding is the caller's (glTF uris arrive decoded from tinygltf). Cost: a few stat calls.
#pragma once
#include <string>

namespace fplay::core {

/// `folder`/`ref`, lexically normalised. Throws FileError("<what> \"<ref>\": refused: <why>") when `ref` is empty,
/// holds a NUL byte, is absolute, climbs out of `folder` ("a/../../b"), leads out of canonical(`folder`) through a
/// symlink (of the folder's part of the path that exists), or names something that exists and is not a regular
/// file; also when `folder` is empty (nowhere to resolve it). `what` names the file and the field.
std::string confinedPath(const std::string& folder, const std::string& ref, const std::string& what);

/// "regular file", "directory", "FIFO", "character device", "block device", "socket", "symlink" for a st_mode.
std::string fileTypeName(unsigned mode);

}  // namespace fplay::core
