// direct_manipulation.h — the player side of direct manipulation (issue 9, docs/manipulation.md): mouse and script
// events → core::Manipulator (core/manipulation.h) → the session's controls. GLFW-, GL- and ImGui-free, so tests
// drive it with an AppContext on the NullRenderer.
//
//   LMB press on the face (no modifier)  pick: a ray through the cursor (OrbitCamera::rayDirection) cast into a
//                                        core::MeshBvh refit to the positions of the frame on screen (the CPU
//                                        evaluator's last frame when it is at the current x and skin pose, else that
//                                        frame evaluated once: jaw LBS and the head skin included) → its nearest
//                                        vertex is the handle: Manipulator::click(vertex, x)
//   motion while dragging                every event posts the goal m = the cursor's point on the plane through the
//                                        handle facing the camera, offset so the press point maps to the handle
//                                        (no jump on the first event)
// Spaces: the face is drawn skinned (o = A_v p for vertex v, A_v = Σ_k w_vk K_{j_vk} at the session's skin pose,
// core/skin.h: a turned head), the manipulator solves in the rig's rest space (p = LBS_jaw(n + B f(x))). Picking, the drag
// plane, goals (postGoal, scripts' "goal" / "by") and the markers are in the drawn space; a goal is mapped to the
// solver as A_h⁻¹ m with the handle's A_h of the pose at the press (rigid for a head skin, so distances, the
// symmetry's mirror and the jaw's RBF all see the drag as on an unturned face). Without a skin both are the same.
//   once per frame, update()             the latest posted goal is solved (Manipulator::solvePending): the goals it
//                                        replaced are dropped, never queued; x → the session. One solve costs
//                                        0.05–1 ms here (docs/benchmarks.md), so it runs within the frame.
//   release                              one undo step of the session (the pose before the click → after), when the
//                                        pose changed
//   Shift+LMB on the face                pins that vertex where it is (Shift+click on a pinned vertex unpins it)
//   Ctrl+LMB drag                        t (the region of influence) += dx / kInfluencePixels; a press on the face
//                                        selects that vertex first; the "influence" quantity (influence_region.h)
//                                        shows S(t) on the mesh
//   Alt+mouse, drags off the face        the camera (viewport_input.h)
// The handle stays selected after release (sphere, shapes panel, tint): whenever the pose changes elsewhere
// (sliders, timeline, undo) the selection is re-clicked at the new pose, so the next drag starts from it.
// Symmetry follows the session's symmetry lock (the same toggle mirrors slider edits). A rig change drops the
// manipulator (built again at the next press: jaw RBF training, symmetry on first use); a representation change
// gives it the new operator (B̄ from vertexRows of the active representation).
#pragma once
#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/manipulation.h"
#include "core/mesh_bvh.h"
#include "core/representation.h"
#include "core/skin.h"
#include "render/camera.h"
#include "render/renderer.h"

namespace fplay::app {

struct AppContext;

/// Pixels of horizontal Ctrl+drag that change t by 1.
constexpr double kInfluencePixels = 400.0;

/// Where the 3D view is, to turn cursor positions (window units, top-left origin, as GLFW reports them) into rays.
struct PickView {
  render::Viewport viewport;     ///< framebuffer pixels, lower-left origin (scene_view.h viewLayout)
  float pixelsPerUnitX = 1.0f;   ///< framebuffer pixels per window unit (HiDPI)
  float pixelsPerUnitY = 1.0f;
  int fbHeight = 1;
};

class DirectManipulation {
 public:
  /// α, β, µ and t (the panel, --alpha/--beta/--mu/--influence, scripts' set_manipulation); symmetry is taken from
  /// the session's lock. Validated (ManipulationOptions::validate) when applied.
  core::ManipulationOptions options;

  // [SECTION] input (window and scripts)
  void setView(const PickView& view) { view_ = view; }
  /// The ray through a cursor position: origin = the eye.
  void rayAt(const render::OrbitCamera& camera, double x, double y, Eigen::Vector3f& origin,
             Eigen::Vector3f& direction) const;
  /// A left-button press at a cursor position. Returns true when it starts a manipulation gesture (the camera
  /// leaves it alone): a hit on the face (any modifier), or Ctrl with a selected handle. False: off the face.
  bool press(AppContext& c, double x, double y, bool shift, bool ctrl);
  /// Motion with the button down (after press returned true).
  void move(AppContext& c, double x, double y);
  /// The button went up: ends the gesture (an undo step when a drag changed the pose).
  void release(AppContext& c);

  // [SECTION] the same by vertex and goal (scripts, tests)
  /// Selects `vertex` as the handle at the current pose and starts a drag gesture. InvalidInput for a bad vertex.
  void pickVertex(AppContext& c, int vertex);
  /// Posts a goal (mesh units, drawn space) for the handle of the gesture started by pickVertex / press.
  void postGoal(AppContext& c, const Eigen::Vector3d& m);
  /// Pins `vertex` at the current pose (toggles: a pinned vertex is unpinned).
  void togglePin(AppContext& c, int vertex);
  void clearPins(AppContext& c);
  /// Deselects the handle (Escape-like; the pose stays).
  void deselect();

  // [SECTION] per frame
  /// Follows rig / representation / pose changes, then solves the latest posted goal (if any) and writes x.
  /// press / move / release / update never throw: an error goes to the popup (and ends the gesture).
  void update(AppContext& c);
  /// options (+ the session's symmetry lock) to the manipulator; InvalidInput with the field for bad values (the
  /// previous options stay).
  void applyOptions(AppContext& c);

  // [SECTION] state for the panel, the markers, the tint and dump_state
  const core::Manipulator* manipulator() const { return man_.get(); }
  bool selected() const { return man_ && man_->active(); }
  bool dragging() const { return gesture_ == Gesture::Drag; }
  bool adjustingInfluence() const { return gesture_ == Gesture::Influence; }
  long long goalsPosted() const { return posted_; }   ///< motion events that posted a goal
  long long goalsSolved() const { return solved_; }   ///< solves run (the others were dropped as stale)
  const std::optional<core::SolveStats>& lastSolve() const { return last_; }
  /// The region of influence per vertex (Manipulator::influenceTint) for the current handle, S(t) and pose; empty
  /// without a selection. Recomputed only when one of those changed (one apply of the representation).
  const Eigen::VectorXf& tint(AppContext& c);
  /// Increments whenever the selection, S(t) or the pose changed (the quantity rewrites its scalars then).
  long long version() const { return version_; }
  /// A rest-space point p of vertex v in the drawn space (A_v p at the skin pose of the last selection or frame).
  Eigen::Vector3d posed(int vertex, const Eigen::Vector3d& p) const;
  /// The handle's click position in the drawn space (Manipulator::clickPosition() is in rest space).
  Eigen::Vector3d clickPosition() const;
  /// The cursor position of the last press or motion (window units): where a script's "drag to" starts.
  Eigen::Vector2d cursor() const { return cursor_; }

 private:
  enum class Gesture { None, Drag, Influence };
  // The input handlers and update() report exceptions to the error popup (the window calls them from GLFW
  // callbacks and its frame loop); these are their bodies.
  bool pressUnguarded(AppContext& c, double x, double y, bool shift, bool ctrl);
  void releaseUnguarded(AppContext& c);
  void updateUnguarded(AppContext& c);
  bool ensure(AppContext& c);  ///< the manipulator for the session's rig and representation; false: no rig
  std::optional<core::RayHit> pick(AppContext& c, double x, double y);
  void select(AppContext& c, int vertex);
  Eigen::Vector3d goalAt(const AppContext& c, double x, double y) const;
  Eigen::VectorXd pose(const AppContext& c) const;
  void refreshSkin(const AppContext& c);  ///< K_ for the session's skin pose
  /// Vertex v's skin transform A_v of K_ (identity without a skin), in double.
  Eigen::Matrix<double, 3, 4> skinAt(int vertex) const;

  PickView view_;
  std::shared_ptr<const core::Rig> rig_;            ///< the rig the manipulator was built for (kept alive for it)
  std::unique_ptr<core::Manipulator> man_;          ///< after rig_: destroyed first
  core::Representation representation_ = core::Representation::Dense;
  core::MeshBvh bvh_;
  core::JointMatrices K_;                           ///< the skin's joint matrices at the session's pose (0 rows: none)
  bool bvhBuilt_ = false;
  Gesture gesture_ = Gesture::None;
  Eigen::VectorXf poseAtSelect_;                    ///< the session's x the selection was clicked / last solved at
  Eigen::VectorXf before_;                          ///< x at the press of a drag (the undo step's "before")
  Eigen::Vector3d pressOffset_ = Eigen::Vector3d::Zero();  ///< handle − the press point on the drag plane
  double pressX_ = 0, influenceAtPress_ = 1;
  Eigen::Vector2d cursor_ = Eigen::Vector2d::Zero();
  long long posted_ = 0, solved_ = 0, version_ = 0, tintVersion_ = -1;
  std::optional<core::SolveStats> last_;
  Eigen::VectorXf tint_;
};

}  // namespace fplay::app
