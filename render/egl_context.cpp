// egl_context.cpp — EGL display selection (surfaceless platform → default display → device), context creation.
#include "render/egl_context.h"

#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <cstdio>
#include <cstring>

#include "render/gl_check.h"

namespace fplay::render {

namespace {
std::string eglErrorText() {
  const EGLint e = eglGetError();
  const char* name = "unknown";
  switch (e) {
    case EGL_NOT_INITIALIZED: name = "EGL_NOT_INITIALIZED"; break;
    case EGL_BAD_ACCESS: name = "EGL_BAD_ACCESS"; break;
    case EGL_BAD_ALLOC: name = "EGL_BAD_ALLOC"; break;
    case EGL_BAD_ATTRIBUTE: name = "EGL_BAD_ATTRIBUTE"; break;
    case EGL_BAD_CONFIG: name = "EGL_BAD_CONFIG"; break;
    case EGL_BAD_CONTEXT: name = "EGL_BAD_CONTEXT"; break;
    case EGL_BAD_DISPLAY: name = "EGL_BAD_DISPLAY"; break;
    case EGL_BAD_MATCH: name = "EGL_BAD_MATCH"; break;
    case EGL_BAD_PARAMETER: name = "EGL_BAD_PARAMETER"; break;
    case EGL_BAD_SURFACE: name = "EGL_BAD_SURFACE"; break;
    default: break;
  }
  char buf[96];
  std::snprintf(buf, sizeof buf, "%s (0x%04x)", name, static_cast<unsigned>(e));
  return buf;
}

bool hasExtension(const char* list, const char* ext) {
  if (!list) return false;
  const std::size_t n = std::strlen(ext);
  for (const char* p = std::strstr(list, ext); p; p = std::strstr(p + 1, ext))
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}
}  // namespace

struct EglContext::Impl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  EGLSurface surface = EGL_NO_SURFACE;
};

EglContext::EglContext() : impl_(std::make_unique<Impl>()) {
  const char* clientExt = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  EGLDisplay dpy = EGL_NO_DISPLAY;
  if (hasExtension(clientExt, "EGL_MESA_platform_surfaceless"))
    dpy = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (dpy == EGL_NO_DISPLAY && hasExtension(clientExt, "EGL_EXT_platform_device")) {
    EGLDeviceEXT devices[8];
    EGLint n = 0;
    if (eglQueryDevicesEXT(8, devices, &n) && n > 0)
      dpy = eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[0], nullptr);
  }
  if (dpy == EGL_NO_DISPLAY) dpy = eglGetDisplay(EGL_DEFAULT_DISPLAY);
  if (dpy == EGL_NO_DISPLAY) throw GlError("eglGetDisplay: no EGL display available: " + eglErrorText());
  EGLint major = 0, minor = 0;
  if (!eglInitialize(dpy, &major, &minor)) throw GlError("eglInitialize: " + eglErrorText());
  impl_->display = dpy;

  const bool surfaceless = hasExtension(eglQueryString(dpy, EGL_EXTENSIONS), "EGL_KHR_surfaceless_context");
  const EGLint cfgAttrs[] = {EGL_SURFACE_TYPE,    surfaceless ? 0 : EGL_PBUFFER_BIT,
                             EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                             EGL_RED_SIZE,        8,
                             EGL_GREEN_SIZE,      8,
                             EGL_BLUE_SIZE,       8,
                             EGL_DEPTH_SIZE,      surfaceless ? 0 : 24,
                             EGL_NONE};
  EGLConfig cfg = nullptr;
  EGLint nCfg = 0;
  if (!eglChooseConfig(dpy, cfgAttrs, &cfg, 1, &nCfg) || nCfg < 1)
    throw GlError("eglChooseConfig: no OpenGL-renderable config: " + eglErrorText());
  if (!eglBindAPI(EGL_OPENGL_API)) throw GlError("eglBindAPI(EGL_OPENGL_API): " + eglErrorText());
  const EGLint ctxAttrs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                             EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  impl_->context = eglCreateContext(dpy, cfg, EGL_NO_CONTEXT, ctxAttrs);
  if (impl_->context == EGL_NO_CONTEXT) throw GlError("eglCreateContext(GL 3.3 core): " + eglErrorText());
  if (!surfaceless) {
    const EGLint pbAttrs[] = {EGL_WIDTH, 1, EGL_HEIGHT, 1, EGL_NONE};
    impl_->surface = eglCreatePbufferSurface(dpy, cfg, pbAttrs);
    if (impl_->surface == EGL_NO_SURFACE) throw GlError("eglCreatePbufferSurface: " + eglErrorText());
  }
  if (!eglMakeCurrent(dpy, impl_->surface, impl_->surface, impl_->context))
    throw GlError("eglMakeCurrent: " + eglErrorText());
  mode_ = surfaceless ? "surfaceless" : "pbuffer";
}

EglContext::~EglContext() {
  if (impl_->display == EGL_NO_DISPLAY) return;
  eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  if (impl_->surface != EGL_NO_SURFACE) eglDestroySurface(impl_->display, impl_->surface);
  if (impl_->context != EGL_NO_CONTEXT) eglDestroyContext(impl_->display, impl_->context);
  eglTerminate(impl_->display);
}

std::string EglContext::rendererString() const {
  const auto* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const auto* v = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  return std::string(r ? r : "?") + " / " + (v ? v : "?");
}

}  // namespace fplay::render
