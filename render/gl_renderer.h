// gl_renderer.h — the OpenGL 3.3 core Renderer (renderer.h): meshes are render::VertexBuffers (GL VBOs, which the
// CUDA evaluator can write through CUDA–GL interop), drawMesh is render::MeshRenderer, readPixels reads the bound
// framebuffer (render/read_pixels.h). Needs a current GL context (GLFW window or render::EglContext) for its whole
// life; meshes must not outlive that context.
#pragma once
#include <memory>

#include "render/mesh_renderer.h"
#include "render/renderer.h"

namespace fplay::render {

class GlRenderer final : public Renderer {
 public:
  /// Compiles the shaders. Throws GlError.
  GlRenderer();
  std::unique_ptr<MeshBuffers> createMesh(int nVertices, const core::Triangles& triangles) override;
  void clear(int width, int height, const Eigen::Vector3f& background) override;
  void drawMesh(const MeshBuffers& mesh, const OrbitCamera& camera, const Viewport& viewport,
                const DrawOptions& options) override;
  void finish() override;  ///< glFinish
  /// The framebuffer bound for drawing (the window's back buffer, or an OffscreenTarget).
  Image readPixels(int width, int height) override;

 private:
  MeshRenderer meshRenderer_;
};

}  // namespace fplay::render
