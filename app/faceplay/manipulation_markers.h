// manipulation_markers.h — the spheres of direct manipulation in the 3D view (direct_manipulation.h): the handle
// (yellow, at o_h(x)), its goal while dragging (white, smaller), the mirror handle with symmetry (orange) and every
// pin (cyan, at its goal). Each sphere is a small lit mesh of the renderer (a UV sphere of kSphereVertices), drawn
// after the face, depth-tested against it; radius = kMarkerRadius × the scene radius (OrbitCamera::radius).
#pragma once
#include <Eigen/Core>
#include <memory>
#include <vector>

#include "render/renderer.h"

namespace fplay::app {

struct AppContext;

constexpr float kMarkerRadius = 0.012f;

/// A marker: where, how large (fraction of the scene radius), which colour.
struct Marker {
  Eigen::Vector3f center = Eigen::Vector3f::Zero();
  float size = kMarkerRadius;
  Eigen::Vector3f color = Eigen::Vector3f::Ones();
};

/// The markers of the current manipulation state (empty without a selection or pins).
std::vector<Marker> manipulationMarkers(const AppContext& c);

class ManipulationMarkers {
 public:
  /// Draws manipulationMarkers(c) into the viewport (after the face).
  void draw(const AppContext& c, render::Renderer& renderer, const render::Viewport& viewport);
  /// Frees the sphere meshes (before the GL context goes, or when the renderer changes).
  void release() { spheres_.clear(); }

 private:
  std::vector<std::unique_ptr<render::MeshBuffers>> spheres_;
  const render::Renderer* renderer_ = nullptr;
};

}  // namespace fplay::app
