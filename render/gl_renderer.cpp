// gl_renderer.cpp — Renderer on OpenGL: VertexBuffers + MeshRenderer + one clear + read-back (gl_renderer.h).
#include "render/gl_renderer.h"

#include <epoxy/gl.h>

#include "core/error.h"
#include "render/gl_check.h"
#include "render/read_pixels.h"
#include "render/vertex_buffers.h"

namespace fplay::render {

GlRenderer::GlRenderer() = default;

std::unique_ptr<MeshBuffers> GlRenderer::createMesh(int nVertices, const core::Triangles& triangles) {
  return std::make_unique<VertexBuffers>(nVertices, triangles);
}

void GlRenderer::clear(int width, int height, const Eigen::Vector3f& background) {
  glViewport(0, 0, width, height);
  glDisable(GL_SCISSOR_TEST);
  glClearColor(background.x(), background.y(), background.z(), 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glCheck("GlRenderer::clear");
}

void GlRenderer::drawMesh(const MeshBuffers& mesh, const OrbitCamera& camera, const Viewport& viewport,
                          const DrawOptions& options) {
  const auto* buffers = dynamic_cast<const VertexBuffers*>(&mesh);
  if (!buffers) throw InvalidInput("GlRenderer::drawMesh: mesh: expected one made by this renderer, got another kind");
  meshRenderer_.draw(*buffers, camera, viewport, options);
}

void GlRenderer::finish() { glFinish(); }

Image GlRenderer::readPixels(int width, int height) {
  GLint framebuffer = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &framebuffer);
  return readFramebuffer(static_cast<unsigned>(framebuffer), width, height);
}

}  // namespace fplay::render
