// file_io.h — whole-file reads and atomic writes. Every file FacePlay writes (glb, hss, pose json, png, clips)
// goes through writeFileAtomic, so a crash, a kill or a full disk never leaves a half-written file where the user's
// file was, and nobody else's file can be made to take the write:
//   1. the data goes to a new temporary file beside <path>, ".<name>.tmp-<pid>-<16 random hex digits>", created with
//      O_CREAT|O_EXCL|O_NOFOLLOW (a planted file or symlink there makes the create fail, and a fresh name is drawn);
//   2. it is written, fsync'd and closed, then renamed over <path> (rename replaces a symlink at <path>, never its
//      target), and the directory is fsync'd so the rename itself survives a power cut;
//   3. temporaries of earlier writes to <path> whose process is gone (killed mid-write) are removed first.
// A killed write therefore leaves either the old file or the new one at <path>, never a mix.
// Reads refuse anything but a regular file and open without blocking, so a FIFO or a device named as input cannot
// hang or feed a reader.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace fplay::core {

/// Reads the whole file. Throws FileError("<path>: cannot open: <strerror>"), "<path>: expected a file, got a
/// directory" (or a FIFO, a device, a socket) and the like.
std::vector<std::uint8_t> readFileBytes(const std::string& path);
std::string readFileText(const std::string& path);

/// Writes atomically (above). Throws FileError naming the path on failure; the previous file at `path`, if any, is
/// left untouched then.
void writeFileAtomic(const std::string& path, const void* data, std::size_t size);
inline void writeFileAtomic(const std::string& path, const std::string& text) {
  writeFileAtomic(path, text.data(), text.size());
}
inline void writeFileAtomic(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  writeFileAtomic(path, bytes.data(), bytes.size());
}

/// The temporary-file name prefix writeFileAtomic uses for `path` (".<name>.tmp-"), for tests and cleanup.
std::string atomicTempPrefix(const std::string& path);

/// Throws InvalidInput("<output>: refusing to overwrite the input <input> (choose another output path)") when
/// `output` names an existing file that is one of `inputs` (the same file, by device and inode: hard links and
/// other spellings of the path included). Inputs that do not exist are ignored.
void checkOutputIsNotInput(const std::string& output, const std::vector<std::string>& inputs);

/// Lower-case extension including the dot (".glb"), or "" when none.
std::string fileExtension(const std::string& path);

}  // namespace fplay::core
