// offscreen_target.h — a framebuffer object (RGBA8 colour + 24-bit depth renderbuffers) to render into without a
// window (headless) and read back as an Image (row 0 at the top). Memory: 8 bytes per pixel on the GL side.
#pragma once
#include "render/image.h"

namespace fplay::render {

class OffscreenTarget {
 public:
  /// Throws InvalidInput for a non-positive or > 16384 size, GlError when the FBO is incomplete.
  OffscreenTarget(int width, int height);
  ~OffscreenTarget();
  OffscreenTarget(const OffscreenTarget&) = delete;
  OffscreenTarget& operator=(const OffscreenTarget&) = delete;

  void bind() const;     ///< draw into this target
  static void unbind();  ///< back to the default framebuffer
  /// glFinish + glReadPixels of the whole target (read_pixels.h). O(w·h).
  Image read() const;
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  int width_, height_;
  unsigned fbo_ = 0, color_ = 0, depth_ = 0;
};

}  // namespace fplay::render
