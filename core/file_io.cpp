// file_io.cpp — readFileBytes / writeFileAtomic (file_io.h; POSIX: open O_EXCL, write, fsync, rename, fsync dir).
#include "core/file_io.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>

#include "core/confined_path.h"
#include "core/error.h"
#include "core/text.h"

namespace fplay::core {

namespace {

namespace fs = std::filesystem;

std::string errnoText() { return std::strerror(errno); }

/// 64 unpredictable bits (getrandom; std::random_device if the kernel call fails).
std::uint64_t randomBits() {
  std::uint64_t v = 0;
  if (::getrandom(&v, sizeof v, 0) == static_cast<ssize_t>(sizeof v)) return v;
  std::random_device rd;
  return (static_cast<std::uint64_t>(rd()) << 32) ^ rd();
}

std::string hex16(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

/// Directory and file name of `path` ("." when it has no directory part).
std::pair<std::string, std::string> splitPath(const std::string& path) {
  const fs::path p(path);
  std::string dir = p.parent_path().string();
  if (dir.empty()) dir = ".";
  return {dir, p.filename().string()};
}

/// The writer's pid in a temporary name's tail: "<pid>-<16 hex>" (this version) or "<pid>" (the "<name>.tmp-<pid>"
/// of earlier versions); 0 when `rest` is neither.
long tempOwner(const std::string& rest, bool withRandom) {
  const std::size_t dash = withRandom ? rest.find('-') : rest.size();
  if (dash == std::string::npos || dash == 0 || dash > 10 || (withRandom && rest.size() != dash + 17)) return 0;
  long pid = 0;
  for (std::size_t i = 0; i < dash; ++i) {
    if (rest[i] < '0' || rest[i] > '9') return 0;
    pid = pid * 10 + (rest[i] - '0');
  }
  for (std::size_t i = dash + 1; i < rest.size(); ++i)
    if (!std::isxdigit(static_cast<unsigned char>(rest[i]))) return 0;
  return pid <= 0x7fffffffL ? pid : 0;
}

/// Removes the temporaries of writes to <name> in `dir` whose process no longer runs (writes that were killed):
/// ".<name>.tmp-<pid>-<hex>", and "<name>.tmp-<pid>" as earlier versions named them.
void removeStaleTemps(const std::string& dir, const std::string& name) {
  const std::string prefix = "." + name + ".tmp-", oldPrefix = name + ".tmp-";
  DIR* d = ::opendir(dir.c_str());
  if (!d) return;
  while (const dirent* e = ::readdir(d)) {
    const std::string entry = e->d_name;
    long pid = 0;
    if (entry.compare(0, prefix.size(), prefix) == 0)
      pid = tempOwner(entry.substr(prefix.size()), true);
    else if (entry.compare(0, oldPrefix.size(), oldPrefix) == 0)
      pid = tempOwner(entry.substr(oldPrefix.size()), false);
    if (pid <= 0) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // alive (or not ours to judge)
    const std::string full = dir + "/" + entry;
    struct stat st {};
    if (::lstat(full.c_str(), &st) == 0 && S_ISREG(st.st_mode)) ::unlink(full.c_str());
  }
  ::closedir(d);
}

}  // namespace

std::vector<std::uint8_t> readFileBytes(const std::string& path) {
  // O_NONBLOCK: opening a FIFO does not wait for a writer; fstat then refuses it (regular files ignore the flag).
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) throw FileError(path + ": cannot open: " + errnoText());
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const std::string why = errnoText();
    ::close(fd);
    throw FileError(path + ": cannot stat: " + why);
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    throw FileError(path + ": expected a file, got a " + fileTypeName(st.st_mode));
  }
  std::vector<std::uint8_t> bytes;
  bytes.reserve(static_cast<std::size_t>(st.st_size));
  std::uint8_t buf[1 << 16];
  for (;;) {
    const ssize_t got = ::read(fd, buf, sizeof buf);
    if (got == 0) break;
    if (got < 0) {
      if (errno == EINTR) continue;
      const std::string why = errnoText();
      ::close(fd);
      throw FileError(path + ": read error: " + why);
    }
    bytes.insert(bytes.end(), buf, buf + got);
  }
  ::close(fd);
  return bytes;
}

std::string readFileText(const std::string& path) {
  auto b = readFileBytes(path);
  return std::string(b.begin(), b.end());
}

std::string atomicTempPrefix(const std::string& path) { return "." + splitPath(path).second + ".tmp-"; }

void writeFileAtomic(const std::string& path, const void* data, std::size_t size) {
  const auto [dir, name] = splitPath(path);
  if (name.empty() || name == "." || name == "..")
    throw FileError(path + ": cannot write: expected a file path, got a folder");
  const std::string prefix = atomicTempPrefix(path);
  removeStaleTemps(dir, name);
  std::string tmp;
  int fd = -1;
  for (int attempt = 0; attempt < 16 && fd < 0; ++attempt) {
    tmp = dir + "/" + prefix + std::to_string(::getpid()) + "-" + hex16(randomBits());
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd < 0 && errno != EEXIST)
      throw FileError(path + ": cannot create temporary file " + tmp + ": " + errnoText());
  }
  if (fd < 0) throw FileError(path + ": cannot create a temporary file in " + dir + ": every name drawn exists");
  auto fail = [&](const std::string& what) {
    const std::string why = errnoText();
    if (fd >= 0) ::close(fd);
    ::unlink(tmp.c_str());
    return FileError(path + ": " + what + ": " + why + " (the previous file, if any, is unchanged)");
  };
  const auto* p = static_cast<const std::uint8_t*>(data);
  std::size_t left = size;
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw fail("write failed");
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) throw fail("flush failed");
  const int closed = ::close(fd);
  fd = -1;
  if (closed != 0) throw fail("flush failed");
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw fail("rename from " + tmp + " failed");
  // the rename is durable once the directory entry is: fsync the directory (best effort where it cannot be opened)
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    const int synced = ::fsync(dfd);
    const int err = errno;
    ::close(dfd);
    if (synced != 0 && err != EINVAL)  // EINVAL: the file system cannot sync directories
      throw FileError(path + ": written, but syncing its folder " + dir + " failed: " + std::strerror(err));
  }
}

void checkOutputIsNotInput(const std::string& output, const std::vector<std::string>& inputs) {
  struct stat out {};
  if (::stat(output.c_str(), &out) != 0) return;  // a new file cannot be an existing input
  for (const std::string& in : inputs) {
    struct stat st {};
    if (in.empty() || ::stat(in.c_str(), &st) != 0) continue;
    if (st.st_dev == out.st_dev && st.st_ino == out.st_ino)
      throw InvalidInput(output + ": refusing to overwrite the input " + in + " (choose another output path)");
  }
}

std::string fileExtension(const std::string& path) {
  return toLower(std::filesystem::path(path).extension().string());
}

}  // namespace fplay::core
