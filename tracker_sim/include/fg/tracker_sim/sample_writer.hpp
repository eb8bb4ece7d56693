// Writes the sample PNG frames (colour | depth, full resolution) off the frame path: a full-resolution
// render plus PNG encoding and the file write took about 55 ms, inside the 16.7 ms camera tick, so every
// sample frame held up the pose it was taken with (real-time runs stopped on a stale pose, 72-74 ms, at
// exactly every 300th frame). The frame path hands the scene over and returns; one worker thread at normal
// scheduling (not the tracker's SCHED_FIFO) renders it with its own camera and writes it. A sample offered
// while the previous one is still being written is skipped and counted. The destructor finishes the
// pending sample before it returns, so a run's last sample is not lost.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>

#include "fg/tracker_sim/synthetic_camera.hpp"

namespace fg::tracker_sim {

class SampleWriter {
 public:
  // camera: renders the samples (whole frames), used only by the worker thread from here on.
  SampleWriter(SyntheticD415 camera, double near_m, double far_m);
  ~SampleWriter();
  SampleWriter(const SampleWriter&) = delete;
  SampleWriter& operator=(const SampleWriter&) = delete;

  // Queues `scene` to be rendered and written to `path`. false: the previous sample is still being
  // written, this one is skipped.
  bool offer(const SceneTruth& scene, const std::string& path);
  // Blocks until nothing is pending (tests, shutdown).
  void flush();

  int64_t written() const { return written_.load(); }
  int64_t skipped() const { return skipped_.load(); }
  int64_t failed() const { return failed_.load(); }
  std::string last_error() const;

 private:
  void run();

  SyntheticD415 camera_;
  double near_m_, far_m_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::optional<std::pair<SceneTruth, std::string>> job_;
  bool busy_ = false;
  bool stop_ = false;
  std::string last_error_;
  std::atomic<int64_t> written_{0}, skipped_{0}, failed_{0};
  std::thread worker_;
};

}  // namespace fg::tracker_sim
