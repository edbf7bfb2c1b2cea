// app_window.cpp — the windowed player: the GLFW window + ImGui backends (glfw_window.h) around the GLFW-free
// parts: the session start (player_session.h), the 3D view (scene_view.h: evaluator lifecycle, fallback policy,
// layout, draw), the script player (script_player.h), the panels (app_context.h) and the mesh's quantities
// (mesh_quantity.h).
//
// Index: [SECTION] GLFW callbacks · [SECTION] one frame · [SECTION] runWindow
#include "app/faceplay/app_window.h"

#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <memory>

#include "app/faceplay/app_context.h"
#include "app/faceplay/glfw_window.h"
#include "app/faceplay/error_heatmap.h"
#include "app/faceplay/headless.h"
#include "app/faceplay/scene_view.h"
#include "app/faceplay/script_player.h"
#include "app/faceplay/viewport_input.h"
#include "core/stopwatch.h"
#include "render/gl_renderer.h"

namespace fplay::app {

namespace {

// [SECTION] GLFW callbacks

/// What the GLFW callbacks reach through the window's user pointer.
struct WindowState {
  AppContext* ctx = nullptr;
  ViewportInput input;
  int viewHeight = 1;  ///< pixels; pan speed
};

Modifiers modsOf(int mods) {
  return {(mods & GLFW_MOD_ALT) != 0, (mods & GLFW_MOD_CONTROL) != 0, (mods & GLFW_MOD_SHIFT) != 0};
}

// installed before ImGui's, which chain to them
void onMouseButton(GLFWwindow* w, int button, int action, int mods) {
  auto* s = static_cast<WindowState*>(glfwGetWindowUserPointer(w));
  if (button > GLFW_MOUSE_BUTTON_MIDDLE) return;
  const MouseButton b = static_cast<MouseButton>(button);
  if (action == GLFW_PRESS) {
    double x, y;
    glfwGetCursorPos(w, &x, &y);
    s->input.press(*s->ctx, b, modsOf(mods), x, y, ImGui::GetIO().WantCaptureMouse);
  } else {
    s->input.release(*s->ctx, b);
  }
}
void onCursor(GLFWwindow* w, double x, double y) {
  auto* s = static_cast<WindowState*>(glfwGetWindowUserPointer(w));
  s->input.move(*s->ctx, x, y, s->viewHeight);
}
void onScroll(GLFWwindow* w, double, double dy) {
  auto* s = static_cast<WindowState*>(glfwGetWindowUserPointer(w));
  s->input.scroll(*s->ctx, dy, ImGui::GetIO().WantCaptureMouse);
}
void onKey(GLFWwindow* w, int key, int, int action, int mods) {
  auto* s = static_cast<WindowState*>(glfwGetWindowUserPointer(w));
  if (action != GLFW_PRESS && action != GLFW_REPEAT) return;
  if (ImGui::GetIO().WantCaptureKeyboard) return;
  int k = key;
  if (key == GLFW_KEY_LEFT) k = ViewportInput::KeyLeft;
  if (key == GLFW_KEY_RIGHT) k = ViewportInput::KeyRight;
  if (key == GLFW_KEY_ESCAPE) k = ViewportInput::KeyEscape;
  if (key == GLFW_KEY_SPACE) k = ' ';
  s->input.key(*s->ctx, k, modsOf(mods));
}
// files dropped on the window: opened by type on the next frame (actionOpenFile)
void onDrop(GLFWwindow* w, int count, const char** paths) {
  auto* s = static_cast<WindowState*>(glfwGetWindowUserPointer(w));
  for (int i = 0; i < count; ++i) s->ctx->ui.dropped.emplace_back(paths[i]);
}
// the window's close button: the same question as File > Quit (unsaved work)
void onClose(GLFWwindow* w) {
  auto* s = static_cast<WindowState*>(glfwGetWindowUserPointer(w));
  glfwSetWindowShouldClose(w, GLFW_FALSE);
  actionRequestQuit(*s->ctx);
}

// [SECTION] one frame

/// The ImGui frame: menu bar, panels, the shown quantity's window, popups.
void drawUi(AppContext& c) {
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
  drawMenuBar(c);
  drawPrimariesPanel(c);
  drawStatsPanel(c);
  drawSecondariesPanel(c);
  drawPosePanel(c);
  drawTimelinePanel(c);
  drawManipulationPanel(c);
  c.quantities.drawUi(c);
  drawHelpWindows(c);
  drawPopups(c);
  ImGui::Render();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

/// A requested screenshot (menu, script) of the whole window, UI included.
void saveRequestedScreenshot(AppContext& c, render::Renderer& renderer, const FrameSize& size) {
  if (c.ui.screenshotPath.empty()) return;
  try {
    render::savePng(renderer.readPixels(size.fbWidth, size.fbHeight), c.ui.screenshotPath);
    c.ui.status = "screenshot " + c.ui.screenshotPath;
  } catch (const std::exception& e) {
    reportError(c, e.what());
  }
  c.ui.screenshotPath.clear();
}

/// Until the window closes, the user quits or the script ends. Returns the exit code (0, or 3 when a script left
/// error popups behind).
int runFrames(GlfwWindow& window, WindowState& ws, render::Renderer& renderer, ScriptPlayer& script,
              std::ostream& err) {
  AppContext& c = *ws.ctx;
  SceneView view;
  core::Stopwatch sinceStart, sincePrevious;
  FrameTimings t;  // one frame's stages; they tile the time from one loop top to the next
  bool firstFrame = true;
  while (!c.ui.quit && !window.shouldClose()) {
    const double dt = sincePrevious.lap() * 1e-3, elapsed = sinceStart.seconds();
    if (!firstFrame) c.ui.stats.add(t, dt * 1000.0);  // the previous frame, now that its wall time is known
    firstFrame = false;
    const core::Stopwatch events;
    glfwPollEvents();
    t = FrameTimings();
    const FrameSize size = window.size();
    ws.viewHeight = std::max(size.fbHeight, 1);
    c.manipulation.setView(pickView(size));
    script.runDue(c, ws.input, ws.viewHeight, elapsed);
    while (!c.ui.dropped.empty()) {  // dropped files, in the order they came
      const std::string path = c.ui.dropped.front();
      c.ui.dropped.erase(c.ui.dropped.begin());
      if (actionOpenFile(c, path)) c.ui.recent.add(path);
    }
    c.session.tick(dt);
    pollBackgroundBuild(c);
    c.manipulation.update(c);  // the latest drag goal, solved within the frame (direct_manipulation.h)
    t.events = events.ms();

    view.update(c, renderer, t);
    view.draw(c, renderer, size, t);
    ws.viewHeight = view.viewHeight();
    const core::Stopwatch ui;
    drawUi(c);
    t.imgui = ui.ms();
    const core::Stopwatch after;  // screenshot and journal: counted with the events
    saveRequestedScreenshot(c, renderer, size);
    updateJournal(c);
    t.events += after.ms();
    const core::Stopwatch swap;
    window.swap();
    t.swap = swap.ms();
  }
  int exitCode = 0;
  if (!script.empty() && !c.ui.errors.empty()) {
    for (const auto& e : c.ui.errors) err << "faceplay: script left an error: " << e << "\n";
    exitCode = 3;
  }
  c.evaluator.reset();  // before the buffers it may have registered with CUDA
  view.release();       // before the GL context goes
  return exitCode;
}

}  // namespace

// [SECTION] runWindow
int runWindow(const AppOptions& o, std::ostream& err) {
  auto ctx = std::make_unique<AppContext>();
  AppContext& c = *ctx;
  std::vector<ScriptEvent> events;
  try {
    if (!o.scriptPath.empty()) events = loadScript(o.scriptPath);
    startSession(c.session, o, err);
    const std::vector<std::string> unused = unusedLines(c.session.rig());
    const std::vector<std::string>& unmapped = c.session.startupUnmapped();  // the --clip file's
    if (!unmapped.empty()) {
      c.ui.listTitle = "Unmapped channels (" + std::to_string(unmapped.size()) + ") in " + o.clipPath;
      c.ui.listLines = unmapped;
      for (const auto& u : unused) c.ui.listLines.push_back("not used from the rig: " + u);
    } else if (!unused.empty()) {
      c.ui.listTitle = "Not used from " + o.rigPath + " (" + std::to_string(unused.size()) + ")";
      c.ui.listLines = unused;
    }
  } catch (const std::exception& e) {
    err << "faceplay: error: " << e.what() << "\n";
    return 1;
  }
  c.ui.draw.wireframe = o.wireframe;
  if (!o.camera.empty()) c.ui.view = parseCameraView(o.camera);
  c.ui.frameAll = o.frameAll;
  configureHeatmap(dynamic_cast<ErrorHeatmap&>(*c.quantities.find("heatmap")), o);
  c.quantities.show(*c.quantities.find("heatmap"), o.heatmap);
  c.device = o.device;
  // the crash journal: on for a user's run; a scripted run journals only to a --recovery-file it names
  const std::string journal = !o.recoveryPath.empty() ? o.recoveryPath
                              : o.scriptPath.empty()  ? RecoveryJournal::defaultPath()
                                                      : "";
  c.journal = RecoveryJournal(journal);
  offerRecovery(c);
  if (o.scriptPath.empty()) c.ui.recent = RecentFiles(RecentFiles::defaultPath());
  c.manipulation.options.alpha = o.alpha;
  c.manipulation.options.beta = o.beta;
  c.manipulation.options.mu = o.mu;
  c.manipulation.options.influence = o.influence;
  ScriptPlayer script(std::move(events));

  WindowState ws;
  ws.ctx = &c;
  GlfwWindow window(o.width, o.height, script.empty(), &ws, {onMouseButton, onCursor, onScroll, onKey, onDrop, onClose});
  if (!window.ok()) {
    err << "faceplay: error: " << window.error() << "\n";
    return 1;
  }
  std::unique_ptr<render::GlRenderer> renderer;
  try {
    renderer = std::make_unique<render::GlRenderer>();
  } catch (const std::exception& e) {  // the shaders did not compile
    err << "faceplay: error: " << e.what() << "\n";
  }
  const int exitCode = renderer ? runFrames(window, ws, *renderer, script, err) : 1;
  renderer.reset();  // before the window's GL context
  if (const int n = c.session.stopBuilds())
    err << "faceplay: waited for " << n << " background HSS build(s) to finish before quitting\n";
  return exitCode;
}

}  // namespace fplay::app
