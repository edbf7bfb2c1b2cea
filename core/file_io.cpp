// file_io.cpp — readFileBytes / writeFileAtomic (POSIX: open, write, fsync, rename).
#include "core/file_io.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "core/error.h"
#include "core/text.h"

namespace fplay::core {

std::vector<std::uint8_t> readFileBytes(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw FileError(path + ": expected a file, got a directory");
  FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw FileError(path + ": cannot open: " + std::strerror(errno));
  std::vector<std::uint8_t> bytes;
  std::uint8_t buf[1 << 16];
  std::size_t got;
  while ((got = std::fread(buf, 1, sizeof buf, f)) > 0) bytes.insert(bytes.end(), buf, buf + got);
  const bool err = std::ferror(f) != 0;
  std::fclose(f);
  if (err) throw FileError(path + ": read error");
  return bytes;
}

std::string readFileText(const std::string& path) {
  auto b = readFileBytes(path);
  return std::string(b.begin(), b.end());
}

void writeFileAtomic(const std::string& path, const void* data, std::size_t size) {
  const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
  int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw FileError(path + ": cannot create temporary file " + tmp + ": " + std::strerror(errno));
  const auto* p = static_cast<const std::uint8_t*>(data);
  std::size_t left = size;
  while (left > 0) {
    ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string why = std::strerror(errno);
      ::close(fd);
      ::unlink(tmp.c_str());
      throw FileError(path + ": write failed: " + why + " (the previous file, if any, is unchanged)");
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw FileError(path + ": flush failed: " + why + " (the previous file, if any, is unchanged)");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw FileError(path + ": rename from " + tmp + " failed: " + why);
  }
}

std::string fileExtension(const std::string& path) {
  return toLower(std::filesystem::path(path).extension().string());
}

}  // namespace fplay::core
