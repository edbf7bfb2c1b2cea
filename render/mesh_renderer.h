// mesh_renderer.h — the GL draw of a VertexBuffers mesh with the orbit camera (GlRenderer's drawMesh): lit smooth
// shading from the evaluated normals, or the mesh's per-vertex scalars through colormap.h over [0, max] (a scalar
// quantity: DrawOptions::scalars), and an optional wireframe overlay. Shaders: shaders/mesh_renderer.vert / .frag
// (embedded at build time). Cost per draw: one indexed triangle draw (+ one line draw for the wireframe).
#pragma once
#include <memory>

#include "render/camera.h"
#include "render/renderer.h"
#include "render/vertex_buffers.h"

namespace fplay::render {

class ShaderProgram;

class MeshRenderer {
 public:
  /// Compiles the shaders (needs a current GL 3.3 core context). Throws GlError.
  MeshRenderer();
  ~MeshRenderer();
  /// Draws the mesh into the viewport of the bound framebuffer, depth-tested; clears nothing (Renderer::clear).
  void draw(const VertexBuffers& mesh, const OrbitCamera& camera, const Viewport& viewport,
            const DrawOptions& options = DrawOptions()) const;

 private:
  std::unique_ptr<ShaderProgram> program_;
};

}  // namespace fplay::render
