// manipulation_markers.cpp — handle / goal / mirror / pin spheres (manipulation_markers.h).
#include "app/faceplay/manipulation_markers.h"

#include <cmath>

#include "app/faceplay/app_context.h"

namespace fplay::app {

namespace {
constexpr int kRings = 8, kSegments = 12;

/// Unit UV sphere: (kRings + 1) × (kSegments + 1) vertices (poles and seam duplicated), 2·kRings·kSegments triangles.
const core::Positions& unitSphere() {
  static const core::Positions p = [] {
    core::Positions u((kRings + 1) * (kSegments + 1), 3);
    for (int r = 0; r <= kRings; ++r)
      for (int s = 0; s <= kSegments; ++s) {
        const float th = float(M_PI) * float(r) / kRings, ph = 2.0f * float(M_PI) * float(s) / kSegments;
        u.row(r * (kSegments + 1) + s) << std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph);
      }
    return u;
  }();
  return p;
}

const core::Triangles& sphereTriangles() {
  static const core::Triangles t = [] {
    core::Triangles f(2 * kRings * kSegments, 3);
    int k = 0;
    for (int r = 0; r < kRings; ++r)
      for (int s = 0; s < kSegments; ++s) {
        const int a = r * (kSegments + 1) + s, b = a + kSegments + 1;
        f.row(k++) << a, b, a + 1;
        f.row(k++) << a + 1, b, b + 1;
      }
    return f;
  }();
  return t;
}
}  // namespace

std::vector<Marker> manipulationMarkers(const AppContext& c) {
  std::vector<Marker> out;
  const DirectManipulation& d = c.manipulation;
  const core::Manipulator* m = d.manipulator();
  if (!m) return out;
  // the manipulator's positions are in rest space: drawn where the (skinned) face is
  auto at = [&](int v, const Eigen::Vector3d& p) { return Eigen::Vector3f(d.posed(v, p).cast<float>()); };
  for (const core::Pin& p : m->pins()) out.push_back({at(p.vertex, p.goal), kMarkerRadius, {0.2f, 0.85f, 0.95f}});
  if (!m->active()) return out;
  const int h = m->handleVertex();
  out.push_back({at(h, m->handlePosition()), kMarkerRadius, {1.0f, 0.85f, 0.1f}});
  if (d.dragging()) out.push_back({at(h, m->goal()), 0.6f * kMarkerRadius, {0.95f, 0.95f, 0.95f}});
  if (m->mirrorVertex() >= 0) out.push_back({at(m->mirrorVertex(), m->mirrorPosition()), kMarkerRadius, {1.0f, 0.5f, 0.1f}});
  return out;
}

void ManipulationMarkers::draw(const AppContext& c, render::Renderer& renderer, const render::Viewport& viewport) {
  const std::vector<Marker> markers = manipulationMarkers(c);
  if (renderer_ != &renderer) {
    spheres_.clear();
    renderer_ = &renderer;
  }
  const core::Positions& u = unitSphere();
  const int V = static_cast<int>(u.rows());
  while (spheres_.size() < markers.size()) spheres_.push_back(renderer.createMesh(V, sphereTriangles()));
  for (std::size_t i = 0; i < markers.size(); ++i) {
    render::MeshBuffers& mesh = *spheres_[i];
    const float r = markers[i].size * c.camera.radius;
    const render::HostVertexView v = mesh.mapHost(false);
    for (int k = 0; k < V; ++k)
      for (int d = 0; d < 3; ++d) {
        v.positions[3 * k + d] = markers[i].center[d] + r * u(k, d);
        v.normals[3 * k + d] = u(k, d);
      }
    mesh.unmapHost();
    render::DrawOptions o;
    o.baseColor = markers[i].color;
    renderer.drawMesh(mesh, c.camera, viewport, o);
  }
}

}  // namespace fplay::app
