// null_renderer.h — a Renderer without GL (STYLE §2; Polyscope's mock_opengl engine): meshes live in host memory,
// clear / drawMesh are recorded instead of rasterized, readPixels returns the last clear colour. Tests of the
// player's logic (evaluator lifecycle, fallback policy, quantities, layout, scripts) run on it with no EGL context
// or display. Every call validates its arguments like the GL renderer, so a test that passes here fails there only
// for a GL reason.
#pragma once
#include <vector>

#include "render/renderer.h"

namespace fplay::render {

/// A MeshBuffers in host memory: what an evaluator wrote is readable afterwards.
class NullMesh final : public MeshBuffers {
 public:
  /// Validates like VertexBuffers (InvalidInput "NullMesh: triangle 0: vertex index: ...").
  NullMesh(int nVertices, const core::Triangles& triangles);
  int nVertices() const override { return data_.nVertices(); }
  int nTriangles() const override { return nTriangles_; }
  int nEdges() const override { return nEdges_; }
  HostVertexView mapHost(bool withScalars) override;
  void unmapHost() override { data_.unmapHost(); }
  void writeScalars(const float* values) override { data_.writeScalars(values); }
  GlBufferNames glBuffers() const override { return {}; }
  void setColors(const core::Colors& colors) override;
  bool hasColors() const override { return colors_.rows() > 0; }
  const core::Colors& colors() const { return colors_; }
  void setSurface(const core::Surface& surface, const core::TexCoords& uv) override;
  const core::Surface& surface() const { return surface_; }  ///< what setSurface was given

  const std::vector<float>& positions() const { return data_.positions(); }  ///< V x 3
  const std::vector<float>& normals() const { return data_.normals(); }      ///< V x 3
  const std::vector<float>& scalars() const { return data_.scalars(); }      ///< V
  int mapCount() const { return maps_; }  ///< mapHost calls so far
  /// Test hook: the next mapHost calls throw GlError("NullMesh::mapHost: ...") — a sink that fails mid-frame.
  bool failMaps = false;

 private:
  int nTriangles_ = 0, nEdges_ = 0, maps_ = 0;  // before data_: the indices are validated before allocating
  HostVertexSink data_;
  core::Colors colors_;
  core::Surface surface_;
};

class NullRenderer final : public Renderer {
 public:
  std::unique_ptr<MeshBuffers> createMesh(int nVertices, const core::Triangles& triangles) override;
  void clear(int width, int height, const Eigen::Vector3f& background) override;
  void drawMesh(const MeshBuffers& mesh, const OrbitCamera& camera, const Viewport& viewport,
                const DrawOptions& options) override;
  void finish() override {}
  Image readPixels(int width, int height) override;

  // [SECTION] what was asked for (tests)
  struct DrawCall {
    const MeshBuffers* mesh = nullptr;
    OrbitCamera camera;
    Viewport viewport;
    DrawOptions options;
  };
  const std::vector<DrawCall>& draws() const { return draws_; }
  int clears() const { return clears_; }
  Eigen::Vector3f lastClearColor() const { return clearColor_; }
  void forget() { draws_.clear(); clears_ = 0; }  ///< between frames of a test

 private:
  std::vector<DrawCall> draws_;
  int clears_ = 0;
  Eigen::Vector3f clearColor_ = Eigen::Vector3f::Zero();
};

}  // namespace fplay::render
