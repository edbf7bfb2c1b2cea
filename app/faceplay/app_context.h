// app_context.h — what the window, the panels, the menu and the script player share: the session, the UI state
// (draw options, popups, panel text fields, stats), the mesh's quantities and the current frame evaluator. One
// AppContext per window; the panels keep no state of their own (no function-local statics).
#pragma once
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/faceplay/file_browser.h"
#include "app/faceplay/direct_manipulation.h"
#include "app/faceplay/frame_evaluator.h"
#include "app/faceplay/mesh_quantity.h"
#include "app/faceplay/player_session.h"
#include "app/faceplay/recovery_journal.h"
#include "app/faceplay/view_framing.h"
#include "render/camera.h"
#include "render/renderer.h"

namespace fplay::app {

/// Rolling per-stage timing for the stats panel (exponential moving average, α = 0.1).
struct StatsState {
  FrameTimings last, avg;
  double frameMs = 0.0, fps = 0.0;  ///< wall time between displayed frames
  long long frames = 0;
  void add(const FrameTimings& t, double wallFrameMs);
};

enum class PathAction {
  None, OpenAny, OpenRig, AttachBlob, ImportClip, SavePose, LoadPose, ExportClip, ExportClipOnly, Screenshot
};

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
  char pathBuffer[1024] = {};                 ///< the browser's file name / path field
  std::string browseDir;                      ///< the browser's folder ("" = the working folder)
  FolderListing listing;                      ///< its entries, read on open, folder change or Refresh
  RecentFiles recent;                         ///< File > Recent files and the browser's list (file_browser.h)
  std::string lastPosePath = "pose.json";
  char posePanelPath[1024] = {};              ///< the pose panel's text field
  std::string posePanelShown;                 ///< the lastPosePath that field last followed
  std::string screenshotPath;        ///< set → the window saves a screenshot after drawing the UI
  std::string status;                ///< one-line message in the status bar
  bool quit = false;                 ///< leave the loop now (after the unsaved-work question, or a script's "quit")
  bool quitAfterSave = false;        ///< the question's Save asked where to save the clip: quit once it is
  bool confirmQuit = false;          ///< the Save / Discard / Cancel question is on screen (actionRequestQuit)
  /// The question was asked before opening this rig (path, blob; actionRequestOpenRig), not before quitting: Save
  /// or Discard open it, Cancel keeps the current one.
  std::optional<std::pair<std::string, std::string>> openAfterAnswer;
  bool closePopups = false;          ///< Esc: close the open menu, or cancel the dialog, this frame (never quits)
  std::string openMenu;              ///< a script's open_menu: the main-menu entry to open next frame
  std::vector<std::string> dropped;  ///< files dropped on the window, opened next frame (actionOpenFile)
  bool showHelp = false, showHowTo = false;  ///< Help > Keyboard shortcuts / How to pose a face
  bool newClipDialog = false;        ///< Timeline > New clip: length and frame rate
  float newClipLength = 5.0f;
  int newClipFps = 30;
  int openPopups = 0;                ///< ImGui popups open after the last frame (menus, dialogs; dump_state)
  bool frameRequested = true;        ///< F, View > a view: frame the model (view_framing.h) from `view`
  CameraView view;                   ///< --camera, View > Front / Side / Three-quarter
  bool frameAll = false;             ///< --frame-all, View > Frame all: the active clip's frames too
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
  RecoveryJournal journal;                 ///< the crash journal (off in tests and headless)
  std::optional<RecoveredWork> recovered;  ///< a previous run's unsaved work, offered at start (panel_work.cpp)
  /// Set by the actions: the 3D view (scene_view.h) rebuilds vertex buffers + evaluator after the rig or the
  /// representation changed.
  bool rigChanged = true, evaluatorChanged = true;
};

// [SECTION] actions — every edit the menus, panels, shortcuts and scripts perform. Errors go to ui.errors (the
// popup); the session is left as it was. Each returns true on success.
bool actionOpenRig(AppContext& c, const std::string& path, const std::string& hssPath = "");
/// File > Open, a recent or dropped file that is a rig, File > Open demo rig: opens it at once without unsaved work
/// (true when it opened), else asks Save / Discard / Cancel as quitting does and opens it after Save or Discard
/// (false now). Scripts' open_rig opens at once.
bool actionRequestOpenRig(AppContext& c, const std::string& path, const std::string& hssPath = "");
bool actionAttachBlob(AppContext& c, const std::string& path);
bool actionImportClip(AppContext& c, const std::string& path);
bool actionSavePose(AppContext& c, const std::string& path);
bool actionLoadPose(AppContext& c, const std::string& path);
bool actionExportClip(AppContext& c, const std::string& path);
/// The active clip alone: .glb/.gltf clip file or Live Link .csv (PlayerSession::exportClipOnly); controls the
/// file cannot carry are listed in the popup.
bool actionExportClipOnly(AppContext& c, const std::string& path);
bool actionNewClip(AppContext& c, double length, double fps);
/// A file dropped on the window or picked in the browser, opened by its type (file_kind.h): a rig (.glb/.gltf
/// rig, .obj or an OBJ folder), a blob (.hss), a clip (.csv, a glTF clip file), a pose (.json).
bool actionOpenFile(AppContext& c, const std::string& path);
/// File > Quit, Ctrl+Q, the window's close button: quits at once without unsaved work, else asks Save / Discard /
/// Cancel (drawPopups). Esc never quits.
void actionRequestQuit(AppContext& c);
/// The question's Save: saves the pose (to the last pose path) and the clips (to the active clip's path, or asks
/// for one); true when everything was saved.
bool actionSaveWork(AppContext& c);
enum class QuitAnswer { Save, Discard, Cancel };
/// The question's buttons (scripts' "answer"): Save quits (or opens the rig asked for) once saved, Discard quits (or
/// opens it), Cancel stays.
void answerQuit(AppContext& c, QuitAnswer a);
/// At start: offers the journal a previous run left for this rig (errors go to the popup, the file is kept).
void offerRecovery(AppContext& c);
/// The offer's buttons: restore puts the work back (undoable), else the journal is removed.
void answerRecovery(AppContext& c, bool restore);
/// Once per frame: the journal follows the session (a write failure is reported once, the journal then stops).
void updateJournal(AppContext& c);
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
void drawPopups(AppContext& c);  ///< error modal, unmapped-channels list, the file browser (path prompt)
void drawHelpWindows(AppContext& c);  ///< panel_help.cpp: Help > Keyboard shortcuts, How to pose a face
void drawHelpMenu(AppContext& c);     ///< panel_help.cpp: the Help menu of the main menu bar
void drawWorkDialogs(AppContext& c);  ///< panel_work.cpp: Save / Discard / Cancel, restore offer, New clip
/// A tooltip for the last item (every control has one).
void tip(const char* text);
/// Esc this frame: a key press ImGui saw (a modal has the keyboard) or the viewport's / a script's (ui.closePopups).
bool escape(const AppContext& c);
// Each quantity draws its own window (MeshQuantities::drawUi; the heatmap legend is in error_heatmap.cpp).

}  // namespace fplay::app
