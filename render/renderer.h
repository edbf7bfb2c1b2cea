// renderer.h — what the player draws with, as an interface (after Polyscope's render::Engine, with its
// render/opengl and render/mock_opengl backends): the OpenGL implementation (gl_renderer.h) draws the window and
// headless renders; the null implementation (null_renderer.h) keeps the vertex data in host memory and records
// what it was asked to draw, so render/ and app/ logic is tested without EGL, GL or a display.
//
//   renderer.createMesh(V, triangles) → MeshBuffers (a VertexSink: evaluators write o, N and scalars into it)
//   per frame: renderer.clear(fb, background); renderer.drawMesh(mesh, camera, viewport, options); [readPixels]
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/rig.h"
#include "render/camera.h"
#include "render/image.h"
#include "render/vertex_sink.h"

namespace fplay::render {

/// A rectangle of the framebuffer in pixels, lower-left origin (GL convention).
struct Viewport {
  int x = 0, y = 0, width = 1, height = 1;
};

/// Colour the surface by the mesh's per-vertex scalars: value / max through colormap.h (0 → blue, >= max → dark
/// red). What a scalar quantity of the mesh (app/faceplay/mesh_quantity.h) asks for while it is shown.
struct ScalarColoring {
  float max = 1.0f;  ///< scalar mapped to the top of the colour map (> 0)
  /// false: the colour map; true: the lit base colour tinted toward red by value / max (the region of influence,
  /// paper Figure 7; app/faceplay/influence_region.h)
  bool tint = false;
};

struct DrawOptions {
  bool wireframe = false;                 ///< overlay unique edges
  std::optional<ScalarColoring> scalars;  ///< set: colour-mapped scalars, lightly lit; else lit by the normals
  Eigen::Vector3f baseColor = Eigen::Vector3f(0.78f, 0.66f, 0.58f);
  Eigen::Vector3f wireColor = Eigen::Vector3f(0.08f, 0.08f, 0.1f);
  Eigen::Vector3f background = Eigen::Vector3f(0.22f, 0.23f, 0.26f);
};

/// The renderer-side data of one mesh: positions, normals and scalars per vertex (written every frame through the
/// VertexSink interface) and the triangle and unique-edge indices (fixed).
class MeshBuffers : public VertexSink {
 public:
  virtual int nTriangles() const = 0;
  virtual int nEdges() const = 0;
  /// Per-vertex base colours (V x 3 linear RGB, Rig::colors: the rig's materials), uploaded once; lit shading then
  /// uses them instead of DrawOptions::baseColor. Throws InvalidInput for a row count other than V.
  virtual void setColors(const core::Colors& colors) = 0;
  virtual bool hasColors() const = 0;
  /// The rig's materials (core::Surface: a base colour and texture per triangle range) and its texture coordinates
  /// (V x 2, or 0 rows), uploaded once; lit shading then draws range by range, albedo = vertex colour ·
  /// baseColorFactor · texture(uv) (a range without a material: the vertex colour or DrawOptions::baseColor).
  /// Throws InvalidInput for an invalid surface or a uv row count other than 0 or V.
  virtual void setSurface(const core::Surface& surface, const core::TexCoords& uv) = 0;
};

/// The rig's colours on its mesh when it has them (Rig::colors); else nothing (one base colour).
void applyRigColors(MeshBuffers& mesh, const core::Colors& colors);
/// The rig's colours and materials on its mesh (Rig::colors, Rig::surface with Rig::uv), what it has of them.
void applyRigSurface(MeshBuffers& mesh, const core::Rig& rig);

class Renderer {
 public:
  virtual ~Renderer() = default;
  /// Vertex data for a mesh of nVertices with these triangles. Throws InvalidInput for nVertices <= 0 or an index
  /// outside [0, nVertices) ("triangle 0: vertex index: expected 0..2, got 5").
  virtual std::unique_ptr<MeshBuffers> createMesh(int nVertices, const core::Triangles& triangles) = 0;
  /// Clears the whole width x height framebuffer to `background` (and depth to far).
  virtual void clear(int width, int height, const Eigen::Vector3f& background) = 0;
  /// Draws a mesh made by this renderer into the viewport (no clear; depth-tested against what is there).
  /// Throws InvalidInput for a mesh from another renderer.
  virtual void drawMesh(const MeshBuffers& mesh, const OrbitCamera& camera, const Viewport& viewport,
                        const DrawOptions& options) = 0;
  /// Waits until the drawing asked for so far is done (frame timings).
  virtual void finish() = 0;
  /// The width x height pixels of the framebuffer drawn into, row 0 at the top, opaque.
  virtual Image readPixels(int width, int height) = 0;
};

/// The unique edges of the triangles (the wireframe) as flattened vertex-index pairs (a, b), a < b, sorted: 2·E
/// values. Validates like createMesh, naming `where` ("VertexBuffers: triangle 0: ..."). O(F log F).
std::vector<std::uint32_t> uniqueEdges(int nVertices, const core::Triangles& triangles, const char* where);

}  // namespace fplay::render
