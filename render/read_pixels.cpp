// read_pixels.cpp — glReadPixels into an Image (read_pixels.h).
#include "render/read_pixels.h"

#include <epoxy/gl.h>

#include "render/gl_check.h"

namespace fplay::render {

Image readFramebuffer(unsigned framebuffer, int width, int height) {
  Image img = blankImage(width, height, "readFramebuffer");
  glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer);
  if (framebuffer == 0) glReadBuffer(GL_BACK);
  glFinish();
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, img.pixels.data());
  glCheck("readFramebuffer");
  for (std::size_t i = 3; i < img.pixels.size(); i += 4) img.pixels[i] = 255;
  flipVertical(img);
  return img;
}

}  // namespace fplay::render
