// gl_check.cpp — glGetError → GlError.
#include "render/gl_check.h"

#include <epoxy/gl.h>

#include <cstdio>

namespace fplay::render {

namespace {
const char* glErrorName(GLenum e) {
  switch (e) {
    case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
    case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
    case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
    default: return "unknown";
  }
}
}  // namespace

void glCheck(const char* where) {
  const GLenum e = glGetError();
  if (e == GL_NO_ERROR) return;
  while (glGetError() != GL_NO_ERROR) {
  }
  char code[16];
  std::snprintf(code, sizeof code, "0x%04x", static_cast<unsigned>(e));
  throw GlError(std::string(where) + ": GL error " + code + " (" + glErrorName(e) + ")");
}

}  // namespace fplay::render
