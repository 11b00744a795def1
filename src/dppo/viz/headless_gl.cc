#include "dppo/viz/headless_gl.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <sstream>
#include <stdexcept>

namespace dppo::viz {

struct HeadlessGl::Impl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
};

namespace {

[[noreturn]] void fail(const std::string& step) {
  std::ostringstream message;
  message << "headless OpenGL: " << step << " failed (EGL error 0x" << std::hex << eglGetError()
          << "); rendering without a display needs Mesa's EGL (Debian: libegl1 libegl-mesa0 "
             "libgl1-mesa-dri)";
  throw std::runtime_error(message.str());
}

EGLDisplay surfaceless_display() {
  const auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!get_display) fail("eglGetPlatformDisplayEXT");
  EGLDisplay display = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (display == EGL_NO_DISPLAY) fail("opening the surfaceless display");
  return display;
}

}  // namespace

HeadlessGl::HeadlessGl() : impl_(std::make_unique<Impl>()) {
  auto& s = *impl_;
  s.display = surfaceless_display();
  EGLint major = 0, minor = 0;
  if (!eglInitialize(s.display, &major, &minor)) fail("eglInitialize");
  const EGLint attributes[] = {EGL_RED_SIZE,
                               8,
                               EGL_GREEN_SIZE,
                               8,
                               EGL_BLUE_SIZE,
                               8,
                               EGL_ALPHA_SIZE,
                               8,
                               EGL_DEPTH_SIZE,
                               24,
                               EGL_STENCIL_SIZE,
                               8,
                               EGL_SURFACE_TYPE,
                               EGL_PBUFFER_BIT,
                               EGL_RENDERABLE_TYPE,
                               EGL_OPENGL_BIT,
                               EGL_NONE};
  EGLConfig config;
  EGLint count = 0;
  if (!eglChooseConfig(s.display, attributes, &config, 1, &count) || count < 1) {
    fail("choosing an RGBA + depth configuration");
  }
  if (!eglBindAPI(EGL_OPENGL_API)) fail("eglBindAPI(OpenGL)");
  s.context = eglCreateContext(s.display, config, EGL_NO_CONTEXT, nullptr);
  if (s.context == EGL_NO_CONTEXT) fail("eglCreateContext");
  // no surface: MuJoCo renders into its own offscreen framebuffer
  if (!eglMakeCurrent(s.display, EGL_NO_SURFACE, EGL_NO_SURFACE, s.context)) {
    fail("eglMakeCurrent");
  }
}

HeadlessGl::~HeadlessGl() {
  eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  if (impl_->context != EGL_NO_CONTEXT) eglDestroyContext(impl_->display, impl_->context);
  eglTerminate(impl_->display);
}

}  // namespace dppo::viz
