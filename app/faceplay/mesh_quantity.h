// mesh_quantity.h — quantities shown on the mesh, after Polyscope's structure / quantity split
// (include/polyscope/structure.h, surface_vertex_scalar_quantity.h): the mesh is the structure; a quantity owns
// how its per-vertex values reach the mesh's scalar channel, how the mesh is drawn while it is shown, and its own
// UI window. The window, the headless renderer, the View menu, the stats panel, the shortcuts, scripts' "toggle"
// and dump_state all go through MeshQuantities, so a new quantity is one file (its class) plus its line in the
// MeshQuantities constructor.
//
//   error_heatmap.h   "heatmap" (H): per-vertex ‖o − o_dense‖₂, written into the mesh by the evaluator
//   influence_region.h "influence" (I): the selected handle's region of influence S(t), a red tint (issue 9)
//
// At most one quantity is shown at a time (it colours the surface): showing one hides the others.
// Per frame:  quantities.configure(evaluator) → evaluator.evaluate(x, mesh) → quantities.update(evaluator, mesh)
//             → quantities.style(drawOptions) → renderer.drawMesh(...) → quantities.drawUi(context)
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "core/rig.h"
#include "render/renderer.h"

namespace fplay::app {

struct AppContext;
class FrameEvaluator;

class MeshQuantity {
 public:
  virtual ~MeshQuantity() = default;

  // [SECTION] identity
  virtual const char* key() const = 0;    ///< "heatmap": scripts' toggle "what", dump_state's field, stats checkbox
  virtual const char* title() const = 0;  ///< "Error heatmap": the View menu item
  virtual char shortcut() const = 0;      ///< 'H' in the viewport (0: none)
  bool shown() const { return shown_; }

  /// A rig was opened (units, default ranges); also before the first frame.
  virtual void setRig(const core::Rig& rig) { (void)rig; }

  // [SECTION] per frame
  /// Before the frame is evaluated, shown or not: what this quantity needs from the evaluator.
  virtual void configure(FrameEvaluator& evaluator) const { (void)evaluator; }
  /// After the frame was evaluated, while shown: the mesh's scalars hold this quantity's values — written by the
  /// evaluator (configure asked for them) or here through mesh.writeScalars().
  virtual void update(const FrameEvaluator& evaluator, render::VertexSink& mesh) = 0;
  /// How the mesh is drawn while shown (sets options.scalars).
  virtual void style(render::DrawOptions& options) const = 0;
  /// Its own ImGui window (legend, range controls) while shown; needs an ImGui frame.
  virtual void drawUi(const AppContext& c) = 0;

 private:
  friend class MeshQuantities;
  bool shown_ = false;
};

/// The quantities of the player's mesh, in menu order.
class MeshQuantities {
 public:
  /// The player's quantities (the list: error_heatmap.h).
  MeshQuantities();
  /// Appends one (tests; a new quantity goes into the constructor's list instead).
  MeshQuantity& add(std::unique_ptr<MeshQuantity> q);

  std::size_t size() const { return list_.size(); }
  MeshQuantity& operator[](std::size_t i) { return *list_[i]; }
  const MeshQuantity& operator[](std::size_t i) const { return *list_[i]; }
  /// By key ("heatmap") or by shortcut ('H'); null when none.
  MeshQuantity* find(const std::string& key);
  MeshQuantity* withShortcut(int key);
  /// Every key, in menu order.
  std::vector<std::string> keys() const;

  /// Shows q (hiding the others) or hides it.
  void show(MeshQuantity& q, bool on);
  void toggle(MeshQuantity& q) { show(q, !q.shown()); }
  /// The shown quantity, or null.
  const MeshQuantity* shown() const;

  void setRig(const core::Rig& rig);

  // [SECTION] per frame (the order in the header comment)
  void configure(FrameEvaluator& evaluator) const;
  void update(const FrameEvaluator& evaluator, render::VertexSink& mesh);
  void style(render::DrawOptions& options) const;
  void drawUi(const AppContext& c);

 private:
  std::vector<std::unique_ptr<MeshQuantity>> list_;
};

}  // namespace fplay::app
