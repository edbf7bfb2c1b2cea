// read_pixels.h — GL framebuffer → Image: the one glReadPixels of render/ (headless renders through
// OffscreenTarget::read, window screenshots through GlRenderer::readPixels). Needs a current GL context.
#pragma once
#include "render/image.h"

namespace fplay::render {

/// glFinish, then the lower-left width x height pixels of `framebuffer` (0 = the window's back buffer), row 0 at
/// the top (flipped from GL's order) and alpha forced to 255 (a window's back buffer may hold any alpha).
/// Throws GlError on a GL error. O(w·h).
Image readFramebuffer(unsigned framebuffer, int width, int height);

}  // namespace fplay::render
