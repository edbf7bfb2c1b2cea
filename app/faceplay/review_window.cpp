// review_window.cpp — the review window: GLFW input → ReviewScreen, the frame loop, screenshots (review_window.h).
// Per frame: poll input, run the script's due events, ReviewScreen::frame (both sides evaluated, then the views
// drawn), the overlay, a requested screenshot, swap.
#include "app/faceplay/review_window.h"

#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <memory>

#include "app/faceplay/glfw_window.h"
#include "app/faceplay/review_screen.h"
#include "app/faceplay/review_script.h"
#include "core/stopwatch.h"
#include "render/gl_renderer.h"

namespace fplay::app {

namespace {

// [SECTION] GLFW callbacks

/// What the callbacks reach through the window's user pointer.
struct ReviewWindowState {
  ReviewScreen* screen = nullptr;
  const core::Stopwatch* clock = nullptr;
};

ReviewWindowState& stateOf(GLFWwindow* w) { return *static_cast<ReviewWindowState*>(glfwGetWindowUserPointer(w)); }

void onMouseButton(GLFWwindow* w, int button, int action, int mods) {
  if (button > GLFW_MOUSE_BUTTON_MIDDLE) return;
  ReviewScreen& s = *stateOf(w).screen;
  const ReviewButton b = static_cast<ReviewButton>(button);
  if (action == GLFW_PRESS) {
    double x, y;
    glfwGetCursorPos(w, &x, &y);
    s.press(b, (mods & GLFW_MOD_ALT) != 0, x, y, ImGui::GetIO().WantCaptureMouse);
  } else {
    s.release(b);
  }
}
void onCursor(GLFWwindow* w, double x, double y) { stateOf(w).screen->move(x, y); }
void onScroll(GLFWwindow* w, double, double dy) { stateOf(w).screen->scroll(dy, ImGui::GetIO().WantCaptureMouse); }
void onKey(GLFWwindow* w, int key, int, int action, int) {
  // presses only: a held Enter must not answer the next trial too
  if (action != GLFW_PRESS || ImGui::GetIO().WantCaptureKeyboard) return;
  std::optional<ReviewKey> k;
  switch (key) {
    case GLFW_KEY_LEFT: k = ReviewKey::Left; break;
    case GLFW_KEY_RIGHT: k = ReviewKey::Right; break;
    case GLFW_KEY_DOWN: k = ReviewKey::Down; break;
    case GLFW_KEY_1: case GLFW_KEY_KP_1: k = ReviewKey::Confidence1; break;
    case GLFW_KEY_2: case GLFW_KEY_KP_2: k = ReviewKey::Confidence2; break;
    case GLFW_KEY_3: case GLFW_KEY_KP_3: k = ReviewKey::Confidence3; break;
    case GLFW_KEY_ENTER: case GLFW_KEY_KP_ENTER: k = ReviewKey::Submit; break;
    case GLFW_KEY_F: k = ReviewKey::Frame; break;
    case GLFW_KEY_ESCAPE: k = ReviewKey::Quit; break;
    default: return;
  }
  ReviewWindowState& st = stateOf(w);
  st.screen->key(*k, st.clock->seconds());
}

// [SECTION] the frame loop

void saveRequestedScreenshot(ReviewScreen& s, render::Renderer& renderer, const FrameSize& size) {
  if (s.screenshotPath.empty()) return;
  try {
    render::savePng(renderer.readPixels(size.fbWidth, size.fbHeight), s.screenshotPath);
  } catch (const std::exception& e) {
    s.errors.push_back(std::string("screenshot: ") + e.what());
  }
  s.screenshotPath.clear();
}

void runFrames(GlfwWindow& window, ReviewScreen& s, render::Renderer& renderer, ReviewScriptPlayer& script,
               const core::Stopwatch& clock) {
  while (!s.quit && !window.shouldClose()) {
    glfwPollEvents();
    const double now = clock.seconds();
    script.runDue(s, now);
    const FrameSize size = window.size();
    s.frame(renderer, size, now);  // both sides evaluated (device work done), then drawn
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    drawReviewOverlay(s, now);
    ImGui::Render();
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    saveRequestedScreenshot(s, renderer, size);
    window.swap();
  }
}

}  // namespace

int runReviewWindow(const AppOptions& o, std::ostream& out, std::ostream& err) {
  std::unique_ptr<ReviewScreen> screen;
  std::vector<ScriptEvent> events;
  try {
    if (!o.scriptPath.empty()) events = loadScript(o.scriptPath);
    screen = openReviewScreen(o, &out, err);
  } catch (const std::exception& e) {
    err << "faceplay: error: " << e.what() << "\n";
    return 1;
  }
  ReviewScreen& s = *screen;
  ReviewScriptPlayer script(std::move(events));
  const core::Stopwatch clock;
  ReviewWindowState state{&s, &clock};
  int exitCode = 0;
  {
    GlfwWindow window(o.width, o.height, script.empty(), &state, {onMouseButton, onCursor, onScroll, onKey});
    if (!window.ok()) {
      err << "faceplay: error: " << window.error() << "\n";
      exitCode = 1;  // the results file exists now (its header): the closing line says how to go on
    } else {
      ImGui::GetIO().ConfigInputTextCursorBlink = false;  // frames do not depend on the time a field was focused
      try {
        render::GlRenderer renderer;
        runFrames(window, s, renderer, script, clock);
        s.view().release();  // before the renderer and the GL context
      } catch (const std::exception& e) {  // the shaders did not compile
        s.view().release();
        err << "faceplay: error: " << e.what() << "\n";
        exitCode = 1;
      }
    }
  }

  if (s.phase() == ReviewPhase::Stopped) {
    err << "faceplay: error: review stopped: " << s.failure() << "\n";
    exitCode = 1;
  }
  if (s.phase() == ReviewPhase::Finished)
    out << "faceplay: review complete: " << s.nAnswered() << " answers in " << s.resultsPath() << "\n";
  else
    out << "faceplay: review paused after " << s.nAnswered() << " of " << s.nTrials()
        << " answers; continue with: faceplay --resume " << s.resultsPath() << "\n";
  for (const std::string& e : s.errors) err << "faceplay: script left an error: " << e << "\n";
  if (!s.errors.empty() && exitCode == 0) exitCode = 3;
  return exitCode;
}

}  // namespace fplay::app
