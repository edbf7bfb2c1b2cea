// app_context.h — what the window, the panels, the menu and the script player share: the session, the UI state
// (draw options, popups, panel text fields, stats), the mesh's quantities and the current frame evaluator. One
// AppContext per window; the panels keep no state of their own (no function-local statics).
#pragma once
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "app/faceplay/direct_manipulation.h"
#include "app/faceplay/frame_evaluator.h"
#include "app/faceplay/mesh_quantity.h"
#include "app/faceplay/player_session.h"
#include "render/camera.h"
#include "render/renderer.h"

namespace fplay::app {

/// Rolling per-stage timing for the stats panel (exponential moving average, α = 0.1).
struct StatsState {
  FrameTimings last, avg;
  double frameMs = 0.0, fps = 0.0;  ///< wall time between displayed frames
  void add(const FrameTimings& t, double wallFrameMs);
};

enum class PathAction { None, OpenRig, AttachBlob, ImportClip, SavePose, LoadPose, ExportClip, Screenshot };

struct UiState {
  render::DrawOptions draw;          ///< wireframe and colours (the shown quantity adds its scalar colouring)
  char search[128] = {};
  bool groupByRegion = true;         ///< primaries grouped by face region (else by name prefix)
  bool showOnlyActiveSecondaries = true;
  std::deque<std::string> errors;    ///< shown one at a time in the "Error" modal
  std::string listTitle;             ///< "Unmapped channels" popup
  std::vector<std::string> listLines;
  PathAction pathAction = PathAction::None;   ///< asked for by a menu item or button: open the path prompt
  PathAction promptOpen = PathAction::None;   ///< the prompt on screen (drawPopups)
  char pathBuffer[1024] = {};
  std::string lastPosePath = "pose.json";
  char posePanelPath[1024] = {};              ///< the pose panel's text field
  std::string posePanelShown;                 ///< the lastPosePath that field last followed
  std::string screenshotPath;        ///< set → the window saves a screenshot after drawing the UI
  std::string status;                ///< one-line message in the status bar
  bool quit = false;
  bool frameRequested = true;        ///< F: frame the model
  StatsState stats;
};

struct AppContext {
  PlayerSession session;
  UiState ui;
  MeshQuantities quantities;  ///< what the mesh shows besides its shading (mesh_quantity.h)
  DirectManipulation manipulation;  ///< pick and drag a vertex (direct_manipulation.h)
  std::unique_ptr<FrameEvaluator> evaluator;
  std::string device = "auto";  ///< --device (evaluator_device.h); set to "cpu" after a CUDA evaluation failure
  render::OrbitCamera camera;
  /// Set by the actions: the 3D view (scene_view.h) rebuilds vertex buffers + evaluator after the rig or the
  /// representation changed.
  bool rigChanged = true, evaluatorChanged = true;
};

// [SECTION] actions — every edit the menus, panels, shortcuts and scripts perform. Errors go to ui.errors (the
// popup); the session is left as it was. Each returns true on success.
bool actionOpenRig(AppContext& c, const std::string& path, const std::string& hssPath = "");
bool actionAttachBlob(AppContext& c, const std::string& path);
bool actionImportClip(AppContext& c, const std::string& path);
bool actionSavePose(AppContext& c, const std::string& path);
bool actionLoadPose(AppContext& c, const std::string& path);
bool actionExportClip(AppContext& c, const std::string& path);
bool actionSetRepresentation(AppContext& c, core::Representation r);
/// Interactive form: an HSS representation that is not built yet is built in the background (the session owns the
/// build; the current representation stays on screen, the menu bar shows a progress bar and a Cancel button) and
/// switched to when done; others switch at once. Scripts use actionSetRepresentation (synchronous, so the next
/// command sees the switch).
bool actionChooseRepresentation(AppContext& c, core::Representation r);
/// Once per frame: installs and switches to a finished background build (errors go to the popup). The session
/// already dropped builds for a rig that was replaced. Returns true when it switched.
bool pollBackgroundBuild(AppContext& c);
/// The menu bar's Cancel: drops the running build (it stops at its next safe point); the current representation
/// stays.
void actionCancelBuild(AppContext& c);
/// A whole slider gesture (undo point + value), as a script's "set_slider" does.
bool actionSetSlider(AppContext& c, const std::string& control, float value);
bool actionKey(AppContext& c);
bool actionDeleteKey(AppContext& c);
void actionUndo(AppContext& c);
void actionRedo(AppContext& c);
void actionTogglePlay(AppContext& c);
void reportError(AppContext& c, const std::string& message);

// [SECTION] panels — one file each (panel_*.cpp). Default layout (first frame; no imgui.ini is kept): primaries on
// the left, stats / secondaries / pose on the right (kRightColumnWidth), timeline along the bottom.
constexpr float kRightColumnWidth = 350.0f;
constexpr float kLeftColumnWidth = 300.0f;
constexpr float kTimelineHeight = 190.0f;
/// Top of the area below the main menu bar, in screen pixels.
float layoutTop();

void drawMenuBar(AppContext& c);
void drawPrimariesPanel(AppContext& c);
void drawSecondariesPanel(AppContext& c);
void drawPosePanel(AppContext& c);
void drawStatsPanel(AppContext& c);
void drawTimelinePanel(AppContext& c);
void drawManipulationPanel(AppContext& c);  ///< α, β, µ, t, symmetry, pins, the shapes of S(t), the last solve
void drawPopups(AppContext& c);  ///< error modal, unmapped-channels list, path prompt
// Each quantity draws its own window (MeshQuantities::drawUi; the heatmap legend is in error_heatmap.cpp).

}  // namespace fplay::app
