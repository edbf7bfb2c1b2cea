// gl_check.h — GL error reporting for render/: GlError and glCheck(), which throws naming the call site and the
// GL error enum (render/ throws, never prints; STYLE.md §5).
#pragma once
#include <stdexcept>
#include <string>

namespace fplay::render {

/// A GL call failed, a context could not be created, or a shader did not compile/link.
class GlError : public std::runtime_error {
 public:
  explicit GlError(const std::string& what) : std::runtime_error(what) {}
};

/// Throws GlError("<where>: GL error 0x0502 (GL_INVALID_OPERATION)") when glGetError() reports one. Needs a current
/// context. Cost: one glGetError round trip (cheap on Mesa; avoid inside inner loops).
void glCheck(const char* where);

}  // namespace fplay::render
