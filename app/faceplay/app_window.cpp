// app_window.cpp — GLFW + ImGui main loop (after imgui's examples/example_glfw_opengl3/main.cpp), viewport input,
// script replay, screenshots.
//
// Index: [SECTION] GLFW callbacks · [SECTION] script dispatch · [SECTION] main loop
#include "app/faceplay/app_window.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <chrono>
#include <fstream>
#include <memory>

#include "app/faceplay/app_context.h"
#include "app/faceplay/evaluator_device.h"
#include "app/faceplay/script.h"
#include "app/faceplay/viewport_input.h"
#include "core/error.h"
#include "core/file_io.h"
#include "render/gl_renderer.h"
#include "render/image.h"

namespace fplay::app {

namespace {

struct WindowState {
  AppContext* ctx = nullptr;
  ViewportInput input;
  int fbHeight = 1;
};

Modifiers modsOf(int mods) {
  return {(mods & GLFW_MOD_ALT) != 0, (mods & GLFW_MOD_CONTROL) != 0, (mods & GLFW_MOD_SHIFT) != 0};
}

// [SECTION] GLFW callbacks (installed before ImGui's, which chain to them)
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
  s->input.move(*s->ctx, x, y, s->fbHeight);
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

// [SECTION] script dispatch: UI actions go through the same action functions as the widgets
void dumpState(AppContext& c, const std::string& path) {
  nlohmann::ordered_json j;
  j["time"] = c.session.playback().time();
  j["playing"] = c.session.playback().playing();
  j["clip"] = c.session.clip() ? c.session.clip()->name : "";
  j["representation"] = core::representationName(c.session.representation());
  j["device"] = c.evaluator ? c.evaluator->device() : "";
  j["fps"] = c.ui.stats.fps;
  j["frames_shown"] = c.session.playback().framesShown();
  j["frames_dropped"] = c.session.playback().framesDropped();
  j["undo_steps"] = c.session.history().size();
  j["wireframe"] = c.ui.draw.wireframe;
  j["heatmap"] = c.ui.heatmap;
  j["camera"] = {{"distance", c.camera.distance}, {"yaw", c.camera.yaw}, {"pitch", c.camera.pitch}};
  nlohmann::ordered_json x = nlohmann::ordered_json::object();
  for (int i = 0; i < c.session.rig().nControls(); ++i) x[c.session.rig().rules.controls[i]] = c.session.controls()[i];
  j["controls"] = x;
  j["errors"] = std::vector<std::string>(c.ui.errors.begin(), c.ui.errors.end());
  core::writeFileAtomic(path, j.dump(2) + "\n");
}

void runEvent(AppContext& c, WindowState& ws, const ScriptEvent& e) {
  const auto& a = e.args;
  const std::string& d = e.action;
  auto str = [&](const char* k) { return a[k].get<std::string>(); };
  try {
    if (d == "set_slider") actionSetSlider(c, str("control"), a["value"].get<float>());
    else if (d == "play") { if (c.session.clip() && !c.session.playback().playing()) c.session.playback().play(); }
    else if (d == "pause") c.session.playback().pause();
    else if (d == "seek") c.session.seek(a["time"].get<double>());
    else if (d == "step") c.session.step(a["frames"].get<int>());
    else if (d == "key") actionKey(c);
    else if (d == "delete_key") actionDeleteKey(c);
    else if (d == "undo") actionUndo(c);
    else if (d == "redo") actionRedo(c);
    else if (d == "save_pose") actionSavePose(c, str("path"));
    else if (d == "load_pose") actionLoadPose(c, str("path"));
    else if (d == "import_clip") actionImportClip(c, str("path"));
    else if (d == "export_clip") actionExportClip(c, str("path"));
    else if (d == "open_rig") actionOpenRig(c, str("path"), a.value("hss", std::string()));
    else if (d == "set_repr") {
      try {  // an unknown name is reported like the action's own errors
        actionSetRepresentation(c, core::parseRepresentation(str("name")));
      } catch (const InvalidInput& bad) {
        reportError(c, bad.what());
      }
    }
    else if (d == "frame") c.ui.frameRequested = true;
    else if (d == "toggle") {
      const std::string w = str("what");
      if (w == "wireframe") c.ui.draw.wireframe = !c.ui.draw.wireframe;
      else if (w == "heatmap") c.ui.heatmap = !c.ui.heatmap;
      else if (w == "symmetry") c.session.symmetryLock = !c.session.symmetryLock;
      else reportError(c, "script: toggle: expected wireframe, heatmap or symmetry, got \"" + w + "\"");
    } else if (d == "screenshot") c.ui.screenshotPath = str("path");
    else if (d == "dump_state") dumpState(c, str("path"));
    else if (d == "mouse_drag") {
      const std::string b = str("button");
      const MouseButton mb = b == "middle" ? MouseButton::Middle : b == "right" ? MouseButton::Right : MouseButton::Left;
      Modifiers m;
      m.alt = a.value("alt", false);
      const double x0 = a["from"][0], y0 = a["from"][1], x1 = a["to"][0], y1 = a["to"][1];
      const int steps = std::max(1, a.value("steps", 10));
      ws.input.press(mb, m, x0, y0, false);
      for (int i = 1; i <= steps; ++i)
        ws.input.move(c, x0 + (x1 - x0) * i / steps, y0 + (y1 - y0) * i / steps, ws.fbHeight);
      ws.input.release(mb);
    } else if (d == "scroll") ws.input.scroll(c, a["notches"].get<double>(), false);
    else if (d == "press_key") {
      const std::string k = str("key");
      Modifiers m;
      m.ctrl = a.value("ctrl", false);
      m.shift = a.value("shift", false);
      int code = k.size() == 1 ? std::toupper(static_cast<unsigned char>(k[0])) : 0;
      if (k == "Space") code = ' ';
      if (k == "Left") code = ViewportInput::KeyLeft;
      if (k == "Right") code = ViewportInput::KeyRight;
      if (k == "Escape") code = ViewportInput::KeyEscape;
      if (!ws.input.key(c, code, m)) reportError(c, "script: press_key: no binding for \"" + k + "\"");
    } else if (d == "quit") c.ui.quit = true;
  } catch (const std::exception& ex) {
    reportError(c, "script event \"" + d + "\" at t=" + std::to_string(e.t) + ": " + ex.what());
  }
}

}  // namespace

// [SECTION] main loop
int runWindow(const AppOptions& o, std::ostream& err) {
  std::vector<ScriptEvent> script;
  auto ctx = std::make_unique<AppContext>();
  AppContext& c = *ctx;
  try {
    if (!o.scriptPath.empty()) script = loadScript(o.scriptPath);
    startSession(c.session, o, err);
  } catch (const std::exception& e) {
    err << "faceplay: error: " << e.what() << "\n";
    return 1;
  }
  c.ui.draw.wireframe = o.wireframe;
  c.ui.heatmap = o.heatmap;
  c.device = o.device;

  glfwSetErrorCallback([](int code, const char* msg) { (void)code; (void)msg; });
  if (!glfwInit()) {
    const char* msg = nullptr;
    glfwGetError(&msg);
    err << "faceplay: error: cannot initialise GLFW (no display? set DISPLAY or use --headless): "
        << (msg ? msg : "unknown") << "\n";
    return 1;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  GLFWwindow* window = glfwCreateWindow(o.width, o.height, "FacePlay", nullptr, nullptr);
  if (!window) {
    const char* msg = nullptr;
    glfwGetError(&msg);
    err << "faceplay: error: cannot create an OpenGL 3.3 core window: " << (msg ? msg : "unknown") << "\n";
    glfwTerminate();
    return 1;
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(script.empty() ? 1 : 0);

  WindowState ws;
  ws.ctx = &c;
  glfwSetWindowUserPointer(window, &ws);
  glfwSetMouseButtonCallback(window, onMouseButton);
  glfwSetCursorPosCallback(window, onCursor);
  glfwSetScrollCallback(window, onScroll);
  glfwSetKeyCallback(window, onKey);

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // deterministic layout (scripts, screenshots)
  ImGui::StyleColorsDark();
  ImGui::GetStyle().WindowRounding = 3.0f;
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");

  int exitCode = 0;
  {
    std::unique_ptr<render::GlRenderer> renderer;
    std::unique_ptr<render::MeshBuffers> mesh;
    try {
      renderer = std::make_unique<render::GlRenderer>();
    } catch (const std::exception& e) {
      err << "faceplay: error: " << e.what() << "\n";
      exitCode = 1;
      c.ui.quit = true;
    }
    std::size_t nextEvent = 0;
    const auto t0 = std::chrono::steady_clock::now();
    auto prev = t0;
    int framesAfterScript = 0;
    bool evalFailed = false;
    while (!c.ui.quit && !glfwWindowShouldClose(window)) {
      glfwPollEvents();
      const auto now = std::chrono::steady_clock::now();
      const double dt = std::chrono::duration<double>(now - prev).count();
      const double elapsed = std::chrono::duration<double>(now - t0).count();
      prev = now;
      int fbw = 1, fbh = 1;
      glfwGetFramebufferSize(window, &fbw, &fbh);
      ws.fbHeight = std::max(fbh, 1);

      while (nextEvent < script.size() && script[nextEvent].t <= elapsed) runEvent(c, ws, script[nextEvent++]);
      if (!script.empty() && nextEvent == script.size() && ++framesAfterScript > 2) c.ui.quit = true;

      c.session.tick(dt);
      pollBackgroundBuild(c);

      FrameTimings t;
      bool creatingCuda = false;
      try {
        if (c.rigChanged) {
          evalFailed = false;
          c.evaluator.reset();
          mesh = renderer->createMesh(c.session.rig().nVertices(), c.session.rig().triangles);
          c.rigChanged = false;
          c.evaluatorChanged = true;
        }
        if (c.evaluatorChanged) {
          std::string note;
          c.evaluator.reset();  // a CUDA evaluator unregisters the VBOs before another registers them
          c.session.representations().get(c.session.representation());  // a build failure is not a CUDA one
          creatingCuda = wantsCuda(c.device, c.session.representation());
          c.evaluator = makeFrameEvaluator(c.device, c.session.rig(), c.session.representations(),
                                           c.session.representation(), &note);
          if (!note.empty()) c.ui.status = note;
          creatingCuda = false;
          c.evaluatorChanged = false;
        }
        if (c.ui.frameRequested) {
          c.camera.frame(c.session.rig().n);
          c.ui.frameRequested = false;
        }
        c.evaluator->setHeatmap(c.ui.heatmap);
        if (!evalFailed) c.evaluator->evaluate(c.session.controls(), *mesh, t);
        if (c.ui.heatmap && c.ui.autoHeatMax) c.ui.heatMax = std::max(c.evaluator->maxError(), 1e-6f);
      } catch (const std::exception& e) {
        // do not report the same failure every frame: a CUDA failure falls back to the CPU once, a CPU failure to
        // the dense reference once
        const bool onCuda = creatingCuda || (c.evaluator && c.evaluator->isCuda());
        creatingCuda = false;
        reportError(c, std::string("evaluation (") + core::representationName(c.session.representation()) +
                           (onCuda ? ", CUDA" : "") +
                           "): " + e.what() + (onCuda ? " — continuing on the CPU" : ""));
        if (onCuda) {
          c.device = "cpu";
          c.evaluator.reset();
          c.evaluatorChanged = true;
        } else if (c.session.representation() != core::Representation::Dense) {
          c.session.setRepresentation(core::Representation::Dense);
          c.evaluatorChanged = true;
        } else {
          evalFailed = true;  // dense failed too: stop evaluating until another rig is opened
        }
      }

      const auto td = std::chrono::steady_clock::now();
      render::DrawOptions draw = c.ui.draw;
      if (c.ui.heatmap) draw.scalars = render::ScalarColoring{c.ui.heatMax};
      renderer->clear(fbw, fbh, draw.background);
      {
        // the 3D view sits between the side panels and above the timeline (framebuffer pixels)
        int winw = 1, winh = 1;
        glfwGetWindowSize(window, &winw, &winh);
        const float sx = float(fbw) / float(std::max(winw, 1)), sy = float(fbh) / float(std::max(winh, 1));
        const int left = int((kLeftColumnWidth + 12) * sx), right = int((kRightColumnWidth + 12) * sx);
        const int bottom = int((kTimelineHeight + 12) * sy), top = int(24 * sy);
        const bool roomy = fbw - left - right > fbw / 4 && fbh - bottom - top > fbh / 4;
        const int vw = roomy ? fbw - left - right : fbw, vh = roomy ? fbh - bottom - top : fbh;
        ws.fbHeight = std::max(vh, 1);
        if (mesh) renderer->drawMesh(*mesh, c.camera, {roomy ? left : 0, roomy ? bottom : 0, vw, vh}, draw);
      }
      t.draw = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - td).count();
      c.ui.stats.add(t, dt * 1000.0);

      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      drawMenuBar(c);
      drawPrimariesPanel(c);
      drawStatsPanel(c);
      drawSecondariesPanel(c);
      drawPosePanel(c);
      drawTimelinePanel(c);
      drawHeatmapLegend(c);
      drawPopups(c);
      ImGui::Render();
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());

      if (!c.ui.screenshotPath.empty()) {
        try {
          render::savePng(renderer->readPixels(fbw, fbh), c.ui.screenshotPath);
          c.ui.status = "screenshot " + c.ui.screenshotPath;
        } catch (const std::exception& e) {
          reportError(c, e.what());
        }
        c.ui.screenshotPath.clear();
      }
      glfwSwapBuffers(window);
    }
    if (!script.empty() && !c.ui.errors.empty()) {
      for (const auto& e : c.ui.errors) err << "faceplay: script left an error: " << e << "\n";
      exitCode = 3;
    }
    c.evaluator.reset();
    mesh.reset();
    renderer.reset();
    if (const int n = c.session.stopBuilds())
      err << "faceplay: waited for " << n << " background HSS build(s) to finish before quitting\n";
  }
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window);
  glfwTerminate();
  return exitCode;
}

}  // namespace fplay::app
