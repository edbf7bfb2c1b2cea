// null_renderer.cpp — the host-memory Renderer (null_renderer.h).
#include "render/null_renderer.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "render/gl_check.h"

namespace fplay::render {

NullMesh::NullMesh(int nVertices, const core::Triangles& triangles)
    : nTriangles_(static_cast<int>(triangles.rows())),
      nEdges_(static_cast<int>(uniqueEdges(nVertices, triangles, "NullMesh").size() / 2)),
      data_(nVertices) {}

void NullMesh::setColors(const core::Colors& colors) {
  if (colors.rows() != nVertices())
    throw InvalidInput("NullMesh::setColors: expected " + std::to_string(nVertices()) + " rows, got " +
                       std::to_string(colors.rows()));
  colors_ = colors;
}

void NullMesh::setSurface(const core::Surface& surface, const core::TexCoords& uv) {
  if (uv.rows() != 0 && uv.rows() != nVertices())
    throw InvalidInput("NullMesh::setSurface: uv: expected 0 or " + std::to_string(nVertices()) + " rows, got " +
                       std::to_string(uv.rows()));
  core::validateSurface(surface, nVertices(), nTriangles(), uv.rows(), "NullMesh::setSurface");
  surface_ = surface;
}

HostVertexView NullMesh::mapHost(bool withScalars) {
  ++maps_;
  if (failMaps) throw GlError("NullMesh::mapHost: failing on purpose (test hook failMaps)");
  return data_.mapHost(withScalars);
}

std::unique_ptr<MeshBuffers> NullRenderer::createMesh(int nVertices, const core::Triangles& triangles) {
  return std::make_unique<NullMesh>(nVertices, triangles);
}

void NullRenderer::clear(int width, int height, const Eigen::Vector3f& background) {
  checkImageSize(width, height, "NullRenderer::clear");
  ++clears_;
  clearColor_ = background;
}

void NullRenderer::drawMesh(const MeshBuffers& mesh, const OrbitCamera& camera, const Viewport& viewport,
                            const DrawOptions& options) {
  if (!dynamic_cast<const NullMesh*>(&mesh))
    throw InvalidInput("NullRenderer::drawMesh: mesh: expected one made by this renderer, got another kind");
  checkImageSize(viewport.width, viewport.height, "NullRenderer::drawMesh: viewport");
  draws_.push_back({&mesh, camera, viewport, options});
}

Image NullRenderer::readPixels(int width, int height) {
  Image img = blankImage(width, height, "NullRenderer::readPixels");
  const auto byte = [](float v) { return static_cast<std::uint8_t>(std::lround(255.0f * std::clamp(v, 0.0f, 1.0f))); };
  for (std::size_t i = 0; i < img.pixels.size(); i += 4) {
    img.pixels[i] = byte(clearColor_.x());
    img.pixels[i + 1] = byte(clearColor_.y());
    img.pixels[i + 2] = byte(clearColor_.z());
    img.pixels[i + 3] = 255;
  }
  return img;
}

}  // namespace fplay::render
