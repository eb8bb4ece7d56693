// Pictures of the hand in motion during a characterization: the simulated hand rendered offscreen
// (MuJoCo's renderer, fg::sim::OffscreenRenderer) every `every_s` of simulated time, each frame captioned
// with what the mode library is doing, written as hand_NNNN.png, and a contact sheet of them at the end.
//
// Frames come from simulator truth (the scene as it is), for people to look at; nothing reads them back.
// A renderer that cannot be made (no GL context) is said once and turns the recorder off: the
// measurements go on without pictures.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

struct mjModel_;

namespace fg::sim {
class HandSim;
class OffscreenRenderer;
}  // namespace fg::sim

namespace fg::modes {

struct FrameOptions {
  std::string dir;            // where hand_NNNN.png and hand_sheet.png go (made if missing)
  double every_s = 0.5;       // simulated seconds between frames (> 0)
  int max_frames = 300;       // frames written at most; later ones are counted as skipped
  std::string camera = "fixed";  // scene camera (fixed, below) or "" for a free view
  int width = 480, height = 360;
};

class FrameRecorder {
 public:
  // Throws std::invalid_argument for every_s <= 0, max_frames < 1 or an empty dir.
  explicit FrameRecorder(FrameOptions options);
  ~FrameRecorder();
  FrameRecorder(const FrameRecorder&) = delete;
  FrameRecorder& operator=(const FrameRecorder&) = delete;

  // Renders `sim` if a frame is due at its time (a simulation whose clock went back, a fresh run, starts
  // its frames again at its own start). `caption` goes under the object name and time.
  void maybe_capture(const fg::sim::HandSim& sim, const std::string& caption);

  // Writes hand_sheet.png from the frames written (false, with why, if there are none or it fails).
  bool write_sheet(std::string* why);

  int written() const { return written_; }
  int skipped() const { return skipped_; }       // due past max_frames
  const std::string& error() const { return error_; }  // why recording stopped ("" if it did not)
  const FrameOptions& options() const { return o_; }

 private:
  FrameOptions o_;
  std::unique_ptr<fg::sim::OffscreenRenderer> renderer_;
  const mjModel_* model_ = nullptr;  // the model renderer_ was made for
  double next_t_ = 0.0, last_t_ = -1.0;
  int written_ = 0, skipped_ = 0;
  std::string error_;
  std::vector<cv::Mat> small_;  // half-size copies for the contact sheet
};

}  // namespace fg::modes
