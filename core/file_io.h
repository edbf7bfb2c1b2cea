// file_io.h — whole-file reads and atomic writes. Every file FacePlay writes (glb, hss, pose json, png, clips)
// goes through writeFileAtomic: data goes to "<path>.tmp-<pid>", is flushed and fsync'd, then renamed over
// <path>, so a crash or a full disk never leaves a half-written file where the user's file was.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace fplay::core {

/// Reads the whole file. Throws FileError("<path>: cannot open: <strerror>") and the like.
std::vector<std::uint8_t> readFileBytes(const std::string& path);
std::string readFileText(const std::string& path);

/// Writes atomically (temp file + fsync + rename). Throws FileError naming the path on failure; the previous
/// file at `path`, if any, is left untouched then.
void writeFileAtomic(const std::string& path, const void* data, std::size_t size);
inline void writeFileAtomic(const std::string& path, const std::string& text) {
  writeFileAtomic(path, text.data(), text.size());
}
inline void writeFileAtomic(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  writeFileAtomic(path, bytes.data(), bytes.size());
}

/// Lower-case extension including the dot (".glb"), or "" when none.
std::string fileExtension(const std::string& path);

}  // namespace fplay::core
