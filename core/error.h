// error.h — the exceptions core/, gpu/ and render/ throw, and FPLAY_ASSERT for invariants.
// Convention (STYLE.md §5): messages name the input, the expected value and the actual one,
// e.g. InvalidInput("rig.glb: accessor 3 (POSITION): expected finite values, got NaN at element 17").
#pragma once
#include <sstream>
#include <stdexcept>
#include <string>

namespace fplay {

/// Bad input at an API boundary (shapes, indices, NaN, names, option ranges).
class InvalidInput : public std::runtime_error {
 public:
  explicit InvalidInput(const std::string& what) : std::runtime_error(what) {}
};

/// A file could not be read, written or parsed. The message starts with the path.
class FileError : public std::runtime_error {
 public:
  explicit FileError(const std::string& what) : std::runtime_error(what) {}
};

/// A broken internal invariant (a bug, not bad input).
class AssertionError : public std::logic_error {
 public:
  explicit AssertionError(const std::string& what) : std::logic_error(what) {}
};

namespace detail {
[[noreturn]] inline void assertFail(const char* cond, const char* file, int line, const std::string& why) {
  std::ostringstream os;
  os << file << ":" << line << ": assertion '" << cond << "' failed: " << why;
  throw AssertionError(os.str());
}
}  // namespace detail

}  // namespace fplay

/// Always-on invariant check (cheap conditions only); throws fplay::AssertionError with file:line.
#define FPLAY_ASSERT(cond, why)                                                    \
  do {                                                                             \
    if (!(cond)) ::fplay::detail::assertFail(#cond, __FILE__, __LINE__, (why));    \
  } while (0)
