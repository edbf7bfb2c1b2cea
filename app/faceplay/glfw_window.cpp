// glfw_window.cpp — GLFW window, GL 3.3 core context and ImGui backends (glfw_window.h).
#include "app/faceplay/glfw_window.h"

#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

namespace fplay::app {

namespace {
std::string lastGlfwError() {
  const char* msg = nullptr;
  glfwGetError(&msg);
  return msg ? msg : "unknown";
}
}  // namespace

GlfwWindow::GlfwWindow(int width, int height, bool vsync, void* user, const GlfwCallbacks& callbacks) {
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
  glfwSetWindowUserPointer(window_, user);
  glfwSetMouseButtonCallback(window_, callbacks.mouseButton);
  glfwSetCursorPosCallback(window_, callbacks.cursor);
  glfwSetScrollCallback(window_, callbacks.scroll);
  glfwSetKeyCallback(window_, callbacks.key);
  if (callbacks.drop) glfwSetDropCallback(window_, callbacks.drop);
  if (callbacks.close) glfwSetWindowCloseCallback(window_, callbacks.close);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // deterministic layout (scripts, screenshots)
  ImGui::StyleColorsDark();
  ImGui::GetStyle().WindowRounding = 3.0f;
  ImGui_ImplGlfw_InitForOpenGL(window_, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");
}

GlfwWindow::~GlfwWindow() {
  if (!window_) return;
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window_);
  glfwTerminate();
}

FrameSize GlfwWindow::size() const {
  FrameSize s;
  glfwGetFramebufferSize(window_, &s.fbWidth, &s.fbHeight);
  glfwGetWindowSize(window_, &s.winWidth, &s.winHeight);
  return s;
}

}  // namespace fplay::app
