// confined_path.cpp — confinedPath (confined_path.h): lexical checks, then the symlink-resolved location.
#include "core/confined_path.h"

#include <sys/stat.h>

#include <filesystem>

#include "core/error.h"
#include "core/text.h"

namespace fplay::core {

namespace fs = std::filesystem;

std::string fileTypeName(unsigned mode) {
  if (S_ISREG(mode)) return "regular file";
  if (S_ISDIR(mode)) return "directory";
  if (S_ISFIFO(mode)) return "FIFO";
  if (S_ISCHR(mode)) return "character device";
  if (S_ISBLK(mode)) return "block device";
  if (S_ISSOCK(mode)) return "socket";
  if (S_ISLNK(mode)) return "symlink";
  return "special file";
}

std::string confinedPath(const std::string& folder, const std::string& ref, const std::string& what) {
  auto refuse = [&](const std::string& why) { return FileError(what + " " + quoted(ref) + ": refused: " + why); };
  if (ref.empty()) throw refuse("empty path");
  if (ref.find('\0') != std::string::npos) throw refuse("it holds a NUL byte");
  if (ref[0] == '/') throw refuse("absolute paths are not allowed (expected a path relative to its folder)");
  if (folder.empty()) throw refuse("there is no folder to resolve it in (the file was read from memory)");
  const fs::path rel = fs::path(ref).lexically_normal();
  if (!rel.empty() && *rel.begin() == "..")
    throw refuse("it climbs out of the folder " + quoted(folder) + " with \"..\"");
  const fs::path joined = (fs::path(folder) / rel).lexically_normal();
  std::error_code ec;
  const fs::path root = fs::canonical(folder, ec);
  if (ec) throw refuse("its folder " + quoted(folder) + " cannot be resolved: " + ec.message());
  // weakly_canonical of a relative path none of whose parts exists stays relative ("shot.png" in the folder "."):
  // resolve it from the absolute folder so that the prefix comparison below compares two absolute paths
  const fs::path real = fs::weakly_canonical(root / rel, ec);
  if (ec) throw refuse("it cannot be resolved: " + ec.message());
  const std::string r = real.string(), f = root.string();
  const bool inside = r == f || (r.size() > f.size() && r.compare(0, f.size(), f) == 0 &&
                                 (f.back() == '/' || r[f.size()] == '/'));
  if (!inside) throw refuse("it leads outside the folder " + quoted(folder) + " (to " + quoted(r) + ") through a symlink");
  struct stat st {};
  if (::stat(real.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
    throw refuse("it names a " + fileTypeName(st.st_mode) + ", expected a regular file");
  return joined.string();
}

}  // namespace fplay::core
