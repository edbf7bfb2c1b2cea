// egl_context.h — a headless OpenGL 3.3 core context through EGL, with no window and no X server: surfaceless
// (EGL_MESA_platform_surfaceless / EGL_KHR_surfaceless_context) when available, else a 1x1 pbuffer. Works on Mesa
// llvmpipe and on NVIDIA's EGL. Rendering then goes to an OffscreenTarget (offscreen_target.h).
#pragma once
#include <memory>
#include <string>

namespace fplay::render {

class EglContext {
 public:
  /// Creates and makes current a GL 3.3 core context. Throws GlError naming the failing EGL call and the error code
  /// (e.g. "eglInitialize: EGL_NOT_INITIALIZED (0x3001)").
  EglContext();
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  /// "surfaceless" or "pbuffer", and the GL_RENDERER / GL_VERSION strings ("llvmpipe (LLVM 15.0.6, 256 bits)").
  const std::string& mode() const { return mode_; }
  std::string rendererString() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string mode_;
};

}  // namespace fplay::render
