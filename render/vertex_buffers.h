// vertex_buffers.h — the GL vertex data of one mesh (GlRenderer's MeshBuffers): a VAO with three VBOs (positions:
// attribute 0, vec3; normals: attribute 1, vec3; scalars, the shown quantity's values: attribute 2, float) and two
// index buffers (triangles, unique edges for the wireframe). Positions/normals/scalars are GL_DYNAMIC_DRAW,
// rewritten every frame by a FrameEvaluator through the VertexSink interface (glMapBufferRange with
// GL_MAP_INVALIDATE_BUFFER_BIT, or CUDA–GL interop on glBuffers()).
// Memory: 28 bytes per vertex + 12 per triangle + 8 per edge. Needs a current GL 3.3 context for every call.
#pragma once
#include <Eigen/Core>

#include "core/rig.h"
#include "render/renderer.h"

namespace fplay::render {

class VertexBuffers final : public MeshBuffers {
 public:
  /// Allocates buffers for V vertices and uploads the triangle and edge indices. Throws InvalidInput for an index
  /// outside [0, V), GlError on a GL failure.
  VertexBuffers(int nVertices, const core::Triangles& triangles);
  ~VertexBuffers() override;
  VertexBuffers(const VertexBuffers&) = delete;
  VertexBuffers& operator=(const VertexBuffers&) = delete;

  int nVertices() const override { return nVertices_; }
  int nTriangles() const override { return nTriangles_; }
  int nEdges() const override { return nEdges_; }
  HostVertexView mapHost(bool withScalars) override;
  void unmapHost() override;
  void writeScalars(const float* values) override;  ///< glBufferSubData of the scalar VBO
  GlBufferNames glBuffers() const override { return {vboPositions_, vboNormals_, vboScalars_}; }
  void setColors(const core::Colors& colors) override;  ///< a static VBO, attribute 3
  bool hasColors() const override { return vboColors_ != 0; }
  /// uv: a static VBO, attribute 4; one GL texture per core::Texture (RGBA8, mipmapped, the glTF sampler's wrap and
  /// filters); the ranges and their materials kept for drawSurface.
  void setSurface(const core::Surface& surface, const core::TexCoords& uv) override;

  /// One range of the surface as MeshRenderer draws it.
  struct SurfaceDraw {
    int firstTriangle = 0, nTriangles = 0;
    bool material = false;                             ///< false: no material (vertex colours or the base colour)
    Eigen::Vector4f color = Eigen::Vector4f::Ones();   ///< baseColorFactor
    unsigned texture = 0;                              ///< GL texture name, 0 = none
  };
  const std::vector<SurfaceDraw>& surfaceDraws() const { return draws_; }  ///< empty: no surface

  /// Whole-buffer uploads (glBufferSubData) — the alternative to mapHost for callers that already hold the data.
  void upload(const float* positions, const float* normals, const float* scalars = nullptr);

  /// Binds the VAO; drawTriangles / drawEdges issue the draw call (the caller has bound a program).
  void drawTriangles() const;
  void drawTriangles(int firstTriangle, int nTriangles) const;  ///< a range of them
  void drawEdges() const;

 private:
  int nVertices_ = 0, nTriangles_ = 0, nEdges_ = 0;
  unsigned vao_ = 0, vboPositions_ = 0, vboNormals_ = 0, vboScalars_ = 0, eboTriangles_ = 0, eboEdges_ = 0, vboColors_ = 0;
  bool mappedScalars_ = false;
  /// A static per-vertex float attribute (V x comps) into vbo (made on first use), bound to `attrib` of the VAO.
  void uploadStatic(unsigned& vbo, const float* data, int comps, unsigned attrib);
  unsigned vboUv_ = 0;
  std::vector<unsigned> textures_;
  std::vector<SurfaceDraw> draws_;
};

}  // namespace fplay::render
