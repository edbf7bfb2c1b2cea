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

HostVertexView NullMesh::mapHost(bool withScalars) {
  ++maps_;
  if (failMaps) throw GlError("NullMesh::mapHost: failing on purpose (test hook failMaps)");
  return data_.mapHost(withScalars);
}

std::unique_ptr<MeshBuffers> NullRenderer::createMesh(int nVertices, const core::Triangles& triangles) {
  return std::make_unique<NullMesh>(nVertices, triangles);
}

void NullRenderer::clear(int width, int height, const Eigen::Vector3f& background) {
  if (width <= 0 || height <= 0)
    throw InvalidInput("NullRenderer::clear: size: expected > 0 x > 0, got " + std::to_string(width) + "x" +
                       std::to_string(height));
  ++clears_;
  clearColor_ = background;
}

void NullRenderer::drawMesh(const MeshBuffers& mesh, const OrbitCamera& camera, const Viewport& viewport,
                            const DrawOptions& options) {
  if (!dynamic_cast<const NullMesh*>(&mesh))
    throw InvalidInput("NullRenderer::drawMesh: mesh: expected one made by this renderer, got another kind");
  if (viewport.width <= 0 || viewport.height <= 0)
    throw InvalidInput("NullRenderer::drawMesh: viewport: expected > 0 x > 0, got " + std::to_string(viewport.width) +
                       "x" + std::to_string(viewport.height));
  draws_.push_back({&mesh, camera, viewport, options});
}

Image NullRenderer::readPixels(int width, int height) {
  if (width <= 0 || height <= 0)
    throw InvalidInput("NullRenderer::readPixels: size: expected > 0 x > 0, got " + std::to_string(width) + "x" +
                       std::to_string(height));
  Image img;
  img.width = width;
  img.height = height;
  img.pixels.resize(static_cast<std::size_t>(width) * height * 4);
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
