// mesh_renderer.cpp — GL state and uniforms for the lit, scalar and wireframe shading paths.
#include "render/mesh_renderer.h"

#include <epoxy/gl.h>

#include <Eigen/LU>

#include "render/gl_check.h"
#include "render/render_shaders.h"
#include "render/shader_program.h"

namespace fplay::render {

MeshRenderer::MeshRenderer()
    : program_(std::make_unique<ShaderProgram>("mesh_renderer", shaders::mesh_renderer_vert,
                                               shaders::mesh_renderer_frag)) {}

MeshRenderer::~MeshRenderer() = default;

void MeshRenderer::draw(const VertexBuffers& mesh, const OrbitCamera& camera, const Viewport& viewport,
                        const DrawOptions& o) const {
  glViewport(viewport.x, viewport.y, viewport.width, viewport.height);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  glDisable(GL_SCISSOR_TEST);
  const Eigen::Matrix4f mv = camera.view();
  const Eigen::Matrix3f nm = mv.topLeftCorner<3, 3>().inverse().transpose();
  program_->use();
  program_->set("uModelView", mv);
  program_->set("uProjection",
                camera.projection(float(viewport.width) / float(viewport.height > 0 ? viewport.height : 1)));
  program_->set("uNormalMatrix", nm);
  program_->set("uMode", o.scalars ? (o.scalars->tint ? 3 : 2) : 0);
  program_->set("uBaseColor", o.baseColor);
  program_->set("uVertexColors", mesh.hasColors() ? 1 : 0);
  program_->set("uScalarMax", o.scalars ? o.scalars->max : 1.0f);
  program_->set("uMaterial", 0);
  program_->set("uTextured", 0);
  program_->set("uTexture", 0);  // texture unit 0
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1.0f, 1.0f);
  const bool colourMapped = o.scalars && !o.scalars->tint;  // the colour map ignores the materials
  if (mesh.surfaceDraws().empty() || colourMapped) {
    mesh.drawTriangles();
  } else {  // one draw per material range
    glActiveTexture(GL_TEXTURE0);
    for (const VertexBuffers::SurfaceDraw& d : mesh.surfaceDraws()) {
      program_->set("uMaterial", d.material ? 1 : 0);
      program_->set("uMaterialColor", d.color);
      program_->set("uTextured", d.texture != 0 ? 1 : 0);
      glBindTexture(GL_TEXTURE_2D, d.texture);
      mesh.drawTriangles(d.firstTriangle, d.nTriangles);
    }
    glBindTexture(GL_TEXTURE_2D, 0);
    program_->set("uMaterial", 0);
    program_->set("uTextured", 0);
  }
  glDisable(GL_POLYGON_OFFSET_FILL);
  if (o.wireframe) {
    program_->set("uMode", 1);
    program_->set("uBaseColor", o.wireColor);
    mesh.drawEdges();
  }
  glUseProgram(0);
  glCheck("MeshRenderer::draw");
}

}  // namespace fplay::render
