#include "fg/modes/frame_recorder.hpp"

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <utility>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "fg/sim/contact_sheet.hpp"
#include "fg/sim/hand_sim.hpp"
#include "fg/sim/offscreen_renderer.hpp"

namespace fg::modes {

namespace fs = std::filesystem;

FrameRecorder::FrameRecorder(FrameOptions options) : o_(std::move(options)) {
  if (!(o_.every_s > 0.0)) throw std::invalid_argument("frames: the interval must be > 0 s");
  if (o_.max_frames < 1) throw std::invalid_argument("frames: at most 0 frames");
  if (o_.dir.empty()) throw std::invalid_argument("frames: no folder");
}

FrameRecorder::~FrameRecorder() = default;

void FrameRecorder::maybe_capture(const fg::sim::HandSim& sim, const std::string& caption) {
  if (!error_.empty()) return;
  const double t = sim.time();
  if (t < last_t_) next_t_ = 0.0;  // a fresh simulation
  last_t_ = t;
  if (t + 1e-9 < next_t_) return;
  next_t_ = t + o_.every_s;
  if (written_ >= o_.max_frames) {
    ++skipped_;
    return;
  }
  try {
    if (!renderer_ || model_ != sim.model()) {
      if (written_ == 0) {
        std::error_code ec;
        fs::create_directories(o_.dir, ec);
        if (ec) {
          error_ = "cannot make the folder '" + o_.dir + "': " + ec.message();
          return;
        }
      }
      renderer_ = std::make_unique<fg::sim::OffscreenRenderer>(sim.model(), o_.width, o_.height);
      model_ = sim.model();
    }
    const std::vector<uint8_t> rgb = renderer_->render(sim.data(), o_.camera);
    cv::Mat img(renderer_->height(), renderer_->width(), CV_8UC3, const_cast<uint8_t*>(rgb.data()));
    cv::Mat bgr;
    cv::cvtColor(img, bgr, cv::COLOR_RGB2BGR);
    char head[96];
    std::snprintf(head, sizeof(head), "%s t=%.2fs%s", sim.object_name().c_str(), t, sim.dropped() ? " DROPPED" : "");
    const cv::Scalar ink(235, 235, 235);
    cv::putText(bgr, head, {8, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.55, ink, 1, cv::LINE_AA);
    cv::putText(bgr, caption, {8, 42}, cv::FONT_HERSHEY_SIMPLEX, 0.45, ink, 1, cv::LINE_AA);
    char name[32];
    std::snprintf(name, sizeof(name), "hand_%04d.png", written_);
    const std::string path = (fs::path(o_.dir) / name).string();
    if (!cv::imwrite(path, bgr)) {
      error_ = "cannot write " + path;
      return;
    }
    cv::Mat small;
    cv::resize(bgr, small, {}, 0.5, 0.5, cv::INTER_AREA);
    small_.push_back(small);
    ++written_;
  } catch (const std::exception& e) {  // RenderError (no GL context), OpenCV errors
    error_ = e.what();
    renderer_.reset();
  }
}

bool FrameRecorder::write_sheet(std::string* why) {
  if (small_.empty()) {
    if (why) *why = error_.empty() ? "no frame was due" : error_;
    return false;
  }
  const cv::Mat sheet = fg::sim::contact_sheet(small_, 12, 4, 1.0);
  const std::string path = (fs::path(o_.dir) / "hand_sheet.png").string();
  try {
    if (cv::imwrite(path, sheet)) return true;
  } catch (const cv::Exception&) {
  }
  if (why) *why = "cannot write " + path;
  return false;
}

}  // namespace fg::modes
