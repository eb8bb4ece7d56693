#include "fg/tracker_sim/sample_writer.hpp"

#include <exception>

#include "fg/common/realtime.hpp"

namespace fg::tracker_sim {

SampleWriter::SampleWriter(SyntheticD415 camera, double near_m, double far_m)
    : camera_(std::move(camera)), near_m_(near_m), far_m_(far_m), worker_([this] { run(); }) {}

SampleWriter::~SampleWriter() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  worker_.join();
}

bool SampleWriter::offer(const SceneTruth& scene, const std::string& path) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (busy_ || job_) {
      ++skipped_;
      return false;
    }
    job_.emplace(scene, path);
  }
  cv_.notify_all();
  return true;
}

void SampleWriter::flush() {
  std::unique_lock<std::mutex> lock(mu_);
  cv_.wait(lock, [this] { return !job_ && !busy_; });
}

std::string SampleWriter::last_error() const {
  std::lock_guard<std::mutex> lock(mu_);
  return last_error_;
}

void SampleWriter::run() {
  // A thread inherits its creator's policy: the tracker's frame thread may be SCHED_FIFO. Samples are for
  // people to look at; they must never compete with the frame path.
  std::string why;
  (void)set_thread_realtime_priority(0, &why);
  std::unique_lock<std::mutex> lock(mu_);
  for (;;) {
    cv_.wait(lock, [this] { return stop_ || job_.has_value(); });
    if (!job_) return;  // stopping with nothing pending
    auto job = std::move(*job_);
    job_.reset();
    busy_ = true;
    lock.unlock();
    std::string error;
    try {
      RgbdFrame full;
      camera_.capture(job.first, camera_.intrinsics().full(), full);
      write_frame_png(job.second, full, near_m_, far_m_);
    } catch (const std::exception& e) {
      error = e.what();
    }
    lock.lock();
    busy_ = false;
    if (error.empty()) {
      ++written_;
    } else {
      ++failed_;
      last_error_ = error;
    }
    cv_.notify_all();
  }
}

}  // namespace fg::tracker_sim
