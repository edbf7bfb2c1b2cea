// glfw_window.h — GLFW + an OpenGL 3.3 core context + the Dear ImGui backends (after imgui's
// examples/example_glfw_opengl3/main.cpp), shared by the player's window (app_window.cpp) and the review window
// (review_window.cpp). The owner's input callbacks are installed before ImGui's, which chain to them; each reaches
// the owner's state through glfwGetWindowUserPointer.
#pragma once
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <string>

#include "app/faceplay/scene_view.h"

namespace fplay::app {

/// The owner's input callbacks (any may be null).
struct GlfwCallbacks {
  GLFWmousebuttonfun mouseButton = nullptr;
  GLFWcursorposfun cursor = nullptr;
  GLFWscrollfun scroll = nullptr;
  GLFWkeyfun key = nullptr;
  GLFWdropfun drop = nullptr;          ///< files dropped on the window
  GLFWwindowclosefun close = nullptr;  ///< the window's close button (the owner may veto: glfwSetWindowShouldClose)
};

/// GLFW + a GL 3.3 core context + the ImGui backends, torn down in reverse by the destructor. No imgui.ini is read
/// or written (deterministic layout for scripts and screenshots).
class GlfwWindow {
 public:
  /// On failure error() says why (no display, no GL 3.3 core context). `user` is the callbacks' user pointer.
  GlfwWindow(int width, int height, bool vsync, void* user, const GlfwCallbacks& callbacks);
  ~GlfwWindow();
  GlfwWindow(const GlfwWindow&) = delete;
  GlfwWindow& operator=(const GlfwWindow&) = delete;

  bool ok() const { return window_ != nullptr; }
  const std::string& error() const { return error_; }
  bool shouldClose() const { return glfwWindowShouldClose(window_); }
  /// Framebuffer pixels and window units of the window now.
  FrameSize size() const;
  void swap() { glfwSwapBuffers(window_); }
  GLFWwindow* handle() const { return window_; }

 private:
  GLFWwindow* window_ = nullptr;
  std::string error_;
};

}  // namespace fplay::app
