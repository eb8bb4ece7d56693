#include "fg/sim/offscreen_renderer.hpp"

#include <algorithm>
#include <cstring>

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <mujoco/mujoco.h>

namespace fg::sim {

struct OffscreenRenderer::Impl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  const mjModel* model = nullptr;
  mjvScene scene;
  mjvCamera camera;
  mjvOption option;
  mjrContext rcon;
  bool made = false;
};

OffscreenRenderer::OffscreenRenderer(const mjModel_* model, int width, int height) : impl_(new Impl) {
  Impl& s = *impl_;
  s.model = model;
  // Mesa's surfaceless platform needs no X server; the default display (X under xvfb-run) is the fallback.
  EGLint major = 0, minor = 0;
  auto get_platform_display =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (get_platform_display != nullptr) {
    s.display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (s.display != EGL_NO_DISPLAY && eglInitialize(s.display, &major, &minor) != EGL_TRUE) {
      s.display = EGL_NO_DISPLAY;
    }
  }
  if (s.display == EGL_NO_DISPLAY) {
    s.display = eglGetDisplay(EGL_DEFAULT_DISPLAY);
    if (s.display == EGL_NO_DISPLAY || eglInitialize(s.display, &major, &minor) != EGL_TRUE) {
      throw RenderError("cannot initialise EGL (error " + std::to_string(eglGetError()) +
                        "); try: xvfb-run -a <command>");
    }
  }
  const EGLint config_attribs[] = {EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_ALPHA_SIZE, 8,
                                   EGL_DEPTH_SIZE, 24, EGL_STENCIL_SIZE, 8, EGL_COLOR_BUFFER_TYPE, EGL_RGB_BUFFER,
                                   EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config;
  EGLint n = 0;
  if (eglChooseConfig(s.display, config_attribs, &config, 1, &n) != EGL_TRUE || n < 1) {
    eglTerminate(s.display);
    throw RenderError("no suitable EGL config for offscreen OpenGL");
  }
  if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) {
    eglTerminate(s.display);
    throw RenderError("cannot bind the EGL OpenGL API");
  }
  s.context = eglCreateContext(s.display, config, EGL_NO_CONTEXT, nullptr);
  if (s.context == EGL_NO_CONTEXT) {
    eglTerminate(s.display);
    throw RenderError("cannot create an EGL context");
  }
  if (eglMakeCurrent(s.display, EGL_NO_SURFACE, EGL_NO_SURFACE, s.context) != EGL_TRUE) {
    eglDestroyContext(s.display, s.context);
    eglTerminate(s.display);
    throw RenderError("cannot make the EGL context current (surfaceless); try: xvfb-run -a <command>");
  }
  mjv_defaultScene(&s.scene);
  mjv_defaultCamera(&s.camera);
  mjv_defaultOption(&s.option);
  mjr_defaultContext(&s.rcon);
  mjv_makeScene(model, &s.scene, 2000);
  mjr_makeContext(model, &s.rcon, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &s.rcon);
  if (s.rcon.currentBuffer != mjFB_OFFSCREEN) throw RenderError("MuJoCo offscreen buffer not available");
  s.made = true;
  width_ = std::min(width, s.rcon.offWidth);
  height_ = std::min(height, s.rcon.offHeight);
}

OffscreenRenderer::~OffscreenRenderer() {
  Impl& s = *impl_;
  if (s.made) {
    mjr_freeContext(&s.rcon);
    mjv_freeScene(&s.scene);
  }
  if (s.display != EGL_NO_DISPLAY) {
    eglMakeCurrent(s.display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (s.context != EGL_NO_CONTEXT) eglDestroyContext(s.display, s.context);
    eglTerminate(s.display);
  }
}

std::vector<uint8_t> OffscreenRenderer::render(const mjData_* data, const std::string& camera) {
  Impl& s = *impl_;
  if (!camera.empty()) {
    const int id = mj_name2id(s.model, mjOBJ_CAMERA, camera.c_str());
    if (id < 0) throw RenderError("the scene has no camera '" + camera + "'");
    s.camera.type = mjCAMERA_FIXED;
    s.camera.fixedcamid = id;
  } else {
    s.camera.type = mjCAMERA_FREE;
    s.camera.lookat[0] = 0;
    s.camera.lookat[1] = 0;
    s.camera.lookat[2] = -0.09;
    s.camera.distance = 0.42;
    s.camera.azimuth = 135;
    s.camera.elevation = -5;
  }
  mjv_updateScene(s.model, const_cast<mjData*>(data), &s.option, nullptr, &s.camera, mjCAT_ALL, &s.scene);
  const mjrRect viewport = {0, 0, width_, height_};
  mjr_render(viewport, &s.scene, &s.rcon);
  std::vector<uint8_t> rgb(static_cast<size_t>(width_) * height_ * 3);
  mjr_readPixels(rgb.data(), nullptr, viewport, &s.rcon);
  // OpenGL's first row is the bottom one.
  const size_t row = static_cast<size_t>(width_) * 3;
  std::vector<uint8_t> tmp(row);
  for (int y = 0; y < height_ / 2; ++y) {
    uint8_t* a = rgb.data() + y * row;
    uint8_t* b = rgb.data() + (height_ - 1 - y) * row;
    std::memcpy(tmp.data(), a, row);
    std::memcpy(a, b, row);
    std::memcpy(b, tmp.data(), row);
  }
  return rgb;
}

}  // namespace fg::sim
