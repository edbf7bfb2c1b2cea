// mesh_renderer.h — draws a VertexBuffers mesh with the orbit camera: lit smooth shading from the evaluated
// normals, an optional wireframe overlay, or the error heatmap (per-vertex scalar in mesh units mapped through
// colormap.h over [0, heatMax]). Shaders: shaders/mesh_renderer.vert / .frag (embedded at build time).
// Cost per draw: one indexed triangle draw (+ one line draw for the wireframe).
#pragma once
#include <Eigen/Core>
#include <memory>

#include "render/camera.h"
#include "render/vertex_buffers.h"

namespace fplay::render {

enum class ShadingMode { Lit, Heatmap };

struct DrawOptions {
  ShadingMode mode = ShadingMode::Lit;
  bool wireframe = false;                                      ///< overlay unique edges
  float heatMax = 1.0f;                                        ///< scalar mapped to the top of the colour map
  Eigen::Vector3f baseColor = Eigen::Vector3f(0.78f, 0.66f, 0.58f);
  Eigen::Vector3f wireColor = Eigen::Vector3f(0.08f, 0.08f, 0.1f);
  Eigen::Vector3f background = Eigen::Vector3f(0.22f, 0.23f, 0.26f);
  int viewportX = 0, viewportY = 0;  ///< lower-left corner of the drawn rectangle in the framebuffer (GL pixels)
};

class ShaderProgram;

class MeshRenderer {
 public:
  /// Compiles the shaders (needs a current GL 3.3 core context). Throws GlError.
  MeshRenderer();
  ~MeshRenderer();
  /// Clears the rectangle (viewportX, viewportY, width, height) of the bound framebuffer and draws the mesh in it.
  void draw(const VertexBuffers& mesh, const OrbitCamera& camera, int width, int height,
            const DrawOptions& options = DrawOptions()) const;

 private:
  std::unique_ptr<ShaderProgram> program_;
};

}  // namespace fplay::render
