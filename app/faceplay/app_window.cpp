// app_window.cpp — the windowed player: GLFW window + ImGui backends (after imgui's
// examples/example_glfw_opengl3/main.cpp) around the GLFW-free parts: the session start (player_session.h), the
// 3D view (scene_view.h: evaluator lifecycle, fallback policy, layout, draw), the script player (script_player.h),
// the panels (app_context.h) and the mesh's quantities (mesh_quantity.h).
//
// Index: [SECTION] GLFW window and callbacks · [SECTION] one frame · [SECTION] runWindow
#include "app/faceplay/app_window.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <memory>

#include "app/faceplay/app_context.h"
#include "app/faceplay/scene_view.h"
#include "app/faceplay/script_player.h"
#include "app/faceplay/viewport_input.h"
#include "core/stopwatch.h"
#include "render/gl_renderer.h"

namespace fplay::app {

namespace {

// [SECTION] GLFW window and callbacks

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
    s->input.press(b, modsOf(mods), x, y, ImGui::GetIO().WantCaptureMouse);
  } else {
    s->input.release(b);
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

/// GLFW + a GL 3.3 core context + the ImGui backends, torn down in reverse by the destructor.
class GlfwWindow {
 public:
  /// On failure error() says why (no display, no GL 3.3 core context).
  GlfwWindow(int width, int height, bool vsync, WindowState& state) {
    glfwSetErrorCallback([](int, const char*) {});
    if (!glfwInit()) {
      error_ = "cannot initialise GLFW (no display? set DISPLAY or use --headless): " + lastGlfwError();
      return;
    }
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    window_ = glfwCreateWindow(width, height, "FacePlay", nullptr, nullptr);
    if (!window_) {
      error_ = "cannot create an OpenGL 3.3 core window: " + lastGlfwError();
      glfwTerminate();
      return;
    }
    glfwMakeContextCurrent(window_);
    glfwSwapInterval(vsync ? 1 : 0);
    glfwSetWindowUserPointer(window_, &state);
    glfwSetMouseButtonCallback(window_, onMouseButton);
    glfwSetCursorPosCallback(window_, onCursor);
    glfwSetScrollCallback(window_, onScroll);
    glfwSetKeyCallback(window_, onKey);
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // deterministic layout (scripts, screenshots)
    ImGui::StyleColorsDark();
    ImGui::GetStyle().WindowRounding = 3.0f;
    ImGui_ImplGlfw_InitForOpenGL(window_, true);
    ImGui_ImplOpenGL3_Init("#version 330 core");
  }
  ~GlfwWindow() {
    if (!window_) return;
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    glfwDestroyWindow(window_);
    glfwTerminate();
  }
  GlfwWindow(const GlfwWindow&) = delete;
  GlfwWindow& operator=(const GlfwWindow&) = delete;

  bool ok() const { return window_ != nullptr; }
  const std::string& error() const { return error_; }
  bool shouldClose() const { return glfwWindowShouldClose(window_); }
  FrameSize size() const {
    FrameSize s;
    glfwGetFramebufferSize(window_, &s.fbWidth, &s.fbHeight);
    glfwGetWindowSize(window_, &s.winWidth, &s.winHeight);
    return s;
  }
  void swap() { glfwSwapBuffers(window_); }

 private:
  static std::string lastGlfwError() {
    const char* msg = nullptr;
    glfwGetError(&msg);
    return msg ? msg : "unknown";
  }
  GLFWwindow* window_ = nullptr;
  std::string error_;
};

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
  c.quantities.drawUi(c);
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
  while (!c.ui.quit && !window.shouldClose()) {
    glfwPollEvents();
    const double dt = sincePrevious.lap() * 1e-3, elapsed = sinceStart.seconds();
    const FrameSize size = window.size();
    ws.viewHeight = std::max(size.fbHeight, 1);
    script.runDue(c, ws.input, ws.viewHeight, elapsed);
    c.session.tick(dt);
    pollBackgroundBuild(c);

    FrameTimings t;
    view.update(c, renderer, t);
    view.draw(c, renderer, size, t);
    ws.viewHeight = view.viewHeight();
    c.ui.stats.add(t, dt * 1000.0);
    drawUi(c);
    saveRequestedScreenshot(c, renderer, size);
    window.swap();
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
    if (!unused.empty()) {
      c.ui.listTitle = "Not used from " + o.rigPath + " (" + std::to_string(unused.size()) + ")";
      c.ui.listLines = unused;
    }
  } catch (const std::exception& e) {
    err << "faceplay: error: " << e.what() << "\n";
    return 1;
  }
  c.ui.draw.wireframe = o.wireframe;
  c.quantities.show(*c.quantities.find("heatmap"), o.heatmap);
  c.device = o.device;
  ScriptPlayer script(std::move(events));

  WindowState ws;
  ws.ctx = &c;
  GlfwWindow window(o.width, o.height, script.empty(), ws);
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
