// vertex_buffers.cpp — VAO/VBO setup, per-frame mapping, wireframe edge extraction.
#include "render/vertex_buffers.h"

#include <epoxy/gl.h>

#include <cstdint>
#include <vector>

#include "core/error.h"
#include "core/mesh_topology.h"
#include "render/gl_check.h"

namespace fplay::render {

VertexBuffers::VertexBuffers(int nVertices, const core::Triangles& triangles)
    : nVertices_(nVertices), nTriangles_(static_cast<int>(triangles.rows())) {
  const std::vector<std::uint32_t> edgeIdx = uniqueEdges(nVertices, triangles, "VertexBuffers");
  nEdges_ = static_cast<int>(edgeIdx.size() / 2);

  glGenVertexArrays(1, &vao_);
  glBindVertexArray(vao_);
  const GLsizeiptr v3 = GLsizeiptr(sizeof(float)) * 3 * nVertices;
  auto makeVbo = [&](unsigned& vbo, GLsizeiptr bytes, GLuint attrib, GLint comps) {
    glGenBuffers(1, &vbo);
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glBufferData(GL_ARRAY_BUFFER, bytes, nullptr, GL_DYNAMIC_DRAW);
    glVertexAttribPointer(attrib, comps, GL_FLOAT, GL_FALSE, 0, nullptr);
    glEnableVertexAttribArray(attrib);
  };
  makeVbo(vboPositions_, v3, 0, 3);
  makeVbo(vboNormals_, v3, 1, 3);
  makeVbo(vboScalars_, GLsizeiptr(sizeof(float)) * nVertices, 2, 1);
  {  // zero scalars so unset ones draw as the bottom of the colour map ("no error")
    std::vector<float> zeros(static_cast<std::size_t>(nVertices), 0.0f);
    glBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(sizeof(float)) * nVertices, zeros.data());
  }
  glGenBuffers(1, &eboTriangles_);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, eboTriangles_);
  std::vector<std::uint32_t> tri(triangles.data(), triangles.data() + 3 * static_cast<std::size_t>(nTriangles_));
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(tri.size() * 4), tri.data(), GL_STATIC_DRAW);
  glGenBuffers(1, &eboEdges_);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, eboEdges_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(edgeIdx.size() * 4), edgeIdx.data(), GL_STATIC_DRAW);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, eboTriangles_);  // the VAO's default index buffer
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glCheck("VertexBuffers: allocate");
}

VertexBuffers::~VertexBuffers() {
  const GLuint bufs[] = {vboPositions_, vboNormals_, vboScalars_, eboTriangles_, eboEdges_, vboColors_};
  glDeleteBuffers(vboColors_ ? 6 : 5, bufs);
  if (vboUv_) glDeleteBuffers(1, &vboUv_);
  if (!textures_.empty()) glDeleteTextures(static_cast<GLsizei>(textures_.size()), textures_.data());
  glDeleteVertexArrays(1, &vao_);
}

void VertexBuffers::uploadStatic(unsigned& vbo, const float* data, int comps, unsigned attrib) {
  glBindVertexArray(vao_);
  if (!vbo) glGenBuffers(1, &vbo);
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(sizeof(float)) * comps * nVertices_, data, GL_STATIC_DRAW);
  glVertexAttribPointer(attrib, comps, GL_FLOAT, GL_FALSE, 0, nullptr);
  glEnableVertexAttribArray(attrib);
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
}

void VertexBuffers::setColors(const core::Colors& colors) {
  if (colors.rows() != nVertices_)
    throw InvalidInput("VertexBuffers::setColors: expected " + std::to_string(nVertices_) + " rows, got " +
                       std::to_string(colors.rows()));
  uploadStatic(vboColors_, colors.data(), 3, 3);
  glCheck("VertexBuffers::setColors");
}

namespace {
/// GL minification filter for a glTF sampler's value (-1: trilinear); mipmapped ones need glGenerateMipmap.
GLint minFilterOf(int f) {
  switch (f) {
    case GL_NEAREST:
    case GL_LINEAR:
    case GL_NEAREST_MIPMAP_NEAREST:
    case GL_LINEAR_MIPMAP_NEAREST:
    case GL_NEAREST_MIPMAP_LINEAR:
    case GL_LINEAR_MIPMAP_LINEAR:
      return f;
    default:
      return GL_LINEAR_MIPMAP_LINEAR;
  }
}
GLint wrapOf(int w) { return w == GL_CLAMP_TO_EDGE || w == GL_MIRRORED_REPEAT ? w : GL_REPEAT; }
}  // namespace

void VertexBuffers::setSurface(const core::Surface& surface, const core::TexCoords& uv) {
  if (uv.rows() != 0 && uv.rows() != nVertices_)
    throw InvalidInput("VertexBuffers::setSurface: uv: expected 0 or " + std::to_string(nVertices_) + " rows, got " +
                       std::to_string(uv.rows()));
  core::validateSurface(surface, nVertices_, nTriangles_, uv.rows(), "VertexBuffers::setSurface");
  if (uv.rows() > 0) uploadStatic(vboUv_, uv.data(), 2, 4);
  if (!textures_.empty()) glDeleteTextures(static_cast<GLsizei>(textures_.size()), textures_.data());
  textures_.assign(surface.textures.size(), 0);
  if (!textures_.empty()) glGenTextures(static_cast<GLsizei>(textures_.size()), textures_.data());
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  for (size_t k = 0; k < surface.textures.size(); ++k) {
    const core::Texture& t = surface.textures[k];
    glBindTexture(GL_TEXTURE_2D, textures_[k]);
    // row 0 of the image is glTF's v = 0, which is GL's t = 0: uploaded as stored
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, t.width, t.height, 0, GL_RGBA, GL_UNSIGNED_BYTE, t.rgba.data());
    glGenerateMipmap(GL_TEXTURE_2D);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrapOf(t.wrapS));
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, wrapOf(t.wrapT));
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, minFilterOf(t.minFilter));
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, t.magFilter == GL_NEAREST ? GL_NEAREST : GL_LINEAR);
  }
  glBindTexture(GL_TEXTURE_2D, 0);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  draws_.clear();
  for (const core::MaterialRange& r : surface.ranges) {
    SurfaceDraw d;
    d.firstTriangle = r.firstTriangle;
    d.nTriangles = r.nTriangles;
    if (r.material >= 0) {
      const core::Material& m = surface.materials[static_cast<size_t>(r.material)];
      d.material = true;
      d.color = m.baseColor;
      if (m.baseColorTexture >= 0) d.texture = textures_[static_cast<size_t>(m.baseColorTexture)];
    }
    draws_.push_back(d);
  }
  glCheck("VertexBuffers::setSurface");
}

HostVertexView VertexBuffers::mapHost(bool withScalars) {
  const GLbitfield access = GL_MAP_WRITE_BIT | GL_MAP_INVALIDATE_BUFFER_BIT;
  const GLsizeiptr v3 = GLsizeiptr(sizeof(float)) * 3 * nVertices_;
  HostVertexView v;
  v.nVertices = nVertices_;
  glBindBuffer(GL_ARRAY_BUFFER, vboPositions_);
  v.positions = static_cast<float*>(glMapBufferRange(GL_ARRAY_BUFFER, 0, v3, access));
  glBindBuffer(GL_ARRAY_BUFFER, vboNormals_);
  v.normals = static_cast<float*>(glMapBufferRange(GL_ARRAY_BUFFER, 0, v3, access));
  mappedScalars_ = withScalars;
  if (withScalars) {
    glBindBuffer(GL_ARRAY_BUFFER, vboScalars_);
    v.scalars = static_cast<float*>(glMapBufferRange(GL_ARRAY_BUFFER, 0, GLsizeiptr(sizeof(float)) * nVertices_, access));
  }
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  if (!v.positions || !v.normals || (withScalars && !v.scalars)) {
    unmapHost();
    glCheck("VertexBuffers::mapHost");
    throw GlError("VertexBuffers::mapHost: glMapBufferRange returned null");
  }
  return v;
}

void VertexBuffers::unmapHost() {
  glBindBuffer(GL_ARRAY_BUFFER, vboPositions_);
  glUnmapBuffer(GL_ARRAY_BUFFER);
  glBindBuffer(GL_ARRAY_BUFFER, vboNormals_);
  glUnmapBuffer(GL_ARRAY_BUFFER);
  if (mappedScalars_) {
    glBindBuffer(GL_ARRAY_BUFFER, vboScalars_);
    glUnmapBuffer(GL_ARRAY_BUFFER);
  }
  mappedScalars_ = false;
  glBindBuffer(GL_ARRAY_BUFFER, 0);
}

void VertexBuffers::upload(const float* positions, const float* normals, const float* scalars) {
  const GLsizeiptr v3 = GLsizeiptr(sizeof(float)) * 3 * nVertices_;
  glBindBuffer(GL_ARRAY_BUFFER, vboPositions_);
  glBufferSubData(GL_ARRAY_BUFFER, 0, v3, positions);
  glBindBuffer(GL_ARRAY_BUFFER, vboNormals_);
  glBufferSubData(GL_ARRAY_BUFFER, 0, v3, normals);
  if (scalars) {
    glBindBuffer(GL_ARRAY_BUFFER, vboScalars_);
    glBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(sizeof(float)) * nVertices_, scalars);
  }
  glBindBuffer(GL_ARRAY_BUFFER, 0);
}

void VertexBuffers::writeScalars(const float* values) {
  glBindBuffer(GL_ARRAY_BUFFER, vboScalars_);
  glBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(sizeof(float)) * nVertices_, values);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
}

void VertexBuffers::drawTriangles() const {
  glBindVertexArray(vao_);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, eboTriangles_);
  glDrawElements(GL_TRIANGLES, 3 * nTriangles_, GL_UNSIGNED_INT, nullptr);
  glBindVertexArray(0);
}

void VertexBuffers::drawTriangles(int firstTriangle, int nTriangles) const {
  glBindVertexArray(vao_);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, eboTriangles_);
  glDrawElements(GL_TRIANGLES, 3 * nTriangles, GL_UNSIGNED_INT,
                 reinterpret_cast<const void*>(static_cast<std::uintptr_t>(firstTriangle) * 3 * sizeof(std::uint32_t)));
  glBindVertexArray(0);
}

void VertexBuffers::drawEdges() const {
  glBindVertexArray(vao_);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, eboEdges_);
  glDrawElements(GL_LINES, 2 * nEdges_, GL_UNSIGNED_INT, nullptr);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, eboTriangles_);
  glBindVertexArray(0);
}

}  // namespace fplay::render
