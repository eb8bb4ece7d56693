// Offscreen rendering of a MuJoCo scene from one of its cameras into RGB images, headless: an EGL
// context (Mesa; no window, no X server needed where Mesa's surfaceless platform is available, else run
// under xvfb-run). Used by sim_render to write pictures of what happened.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

struct mjModel_;
struct mjData_;

namespace fg::sim {

class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class OffscreenRenderer {
 public:
  // Creates the GL context and MuJoCo's render context for `model`; throws RenderError if no context can
  // be made (message says what to try). width/height are clamped to the model's offscreen buffer size.
  OffscreenRenderer(const mjModel_* model, int width, int height);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  // Renders `data` from the named fixed camera (or a free camera looking at the palm if camera is "").
  // Returns width*height*3 bytes, RGB, top row first.
  std::vector<uint8_t> render(const mjData_* data, const std::string& camera);
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int width_ = 0;
  int height_ = 0;
};

}  // namespace fg::sim
