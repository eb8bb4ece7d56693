// Frame jobs run one after another, in submission order, on one worker thread (or inline), so that a
// lockstep tracker can let the simulation step on while it renders and estimates: each frame's tracking
// starts from the previous frame's estimate, so frames never run concurrently, only overlapped with the
// rest of the stack.
#pragma once

#include <cmath>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>
#include <utility>

namespace fg::tracker_sim {

// How many frames may still be in flight when the tracker answers a lockstep tick, for an estimate that
// is published latency_ms after its capture and frames every period_ms: the frame captured at tick k is
// needed first at the first tick at or after its publish time, tick k + ceil(latency / period), so it must
// be out before the tracker answers the tick before that one. 0 = publish before answering the capture tick.
inline std::size_t frames_in_flight(double latency_ms, double period_ms) {
  if (!(period_ms > 0.0) || !(latency_ms >= 0.0)) throw std::invalid_argument("frames_in_flight: bad latency or period");
  const auto first_use = static_cast<long>(std::ceil(latency_ms / period_ms - 1e-9));
  return first_use > 1 ? static_cast<std::size_t>(first_use - 1) : 0;
}

template <class Out>
class FramePipeline {
 public:
  // threaded = false runs each job inside submit() (real time: the tick waits for its frame anyway).
  explicit FramePipeline(bool threaded) : threaded_(threaded) {
    if (threaded_) worker_ = std::thread([this] { run(); });
  }
  ~FramePipeline() {
    if (!threaded_) return;
    {
      std::lock_guard<std::mutex> lock(mu_);
      stopping_ = true;
    }
    cv_.notify_all();
    worker_.join();
  }
  FramePipeline(const FramePipeline&) = delete;
  FramePipeline& operator=(const FramePipeline&) = delete;

  void submit(std::function<Out()> job) {
    if (!threaded_) {
      done_.push_back(job());
      ++in_flight_;
      return;
    }
    {
      std::lock_guard<std::mutex> lock(mu_);
      jobs_.push_back(std::move(job));
      ++in_flight_;
    }
    cv_.notify_all();
  }
  // Frames submitted and not yet popped.
  std::size_t in_flight() const {
    std::lock_guard<std::mutex> lock(mu_);
    return in_flight_;
  }
  // The oldest frame's result, waiting for it if it is still being processed. Throws if nothing is in
  // flight; rethrows what the job threw.
  Out pop() {
    std::unique_lock<std::mutex> lock(mu_);
    if (in_flight_ == 0) throw std::logic_error("FramePipeline::pop with nothing in flight");
    cv_.wait(lock, [this] { return !done_.empty(); });
    Result r = std::move(done_.front());
    done_.pop_front();
    --in_flight_;
    lock.unlock();
    if (r.error) std::rethrow_exception(r.error);
    return std::move(*r.value);
  }

 private:
  struct Result {
    Result() = default;
    Result(Out v) : value(std::move(v)) {}  // NOLINT: implicit, for the inline path
    std::optional<Out> value;
    std::exception_ptr error;
  };
  void run() {
    std::unique_lock<std::mutex> lock(mu_);
    for (;;) {
      cv_.wait(lock, [this] { return stopping_ || !jobs_.empty(); });
      if (jobs_.empty()) return;  // stopping, nothing left
      auto job = std::move(jobs_.front());
      jobs_.pop_front();
      lock.unlock();
      Result r;
      try {
        r.value.emplace(job());
      } catch (...) {
        r.error = std::current_exception();
      }
      lock.lock();
      done_.push_back(std::move(r));
      cv_.notify_all();
    }
  }

  const bool threaded_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::deque<std::function<Out()>> jobs_;
  std::deque<Result> done_;
  std::size_t in_flight_ = 0;
  bool stopping_ = false;
  std::thread worker_;
};

}  // namespace fg::tracker_sim
