// The tracker_sim process over a private LCM UDP bus: fed SIM_TRUTH by this test (as sim_driver would), it
// must publish valid OBJECT_POSE at its frame rate with capture time and latency, track the object, reject a
// hostile datagram and a NaN truth (counted in HEALTH), and run as a lockstep participant.
#include "fg/common/bus.hpp"
#include "fg/common/channels.hpp"
#include "fg/common/lockstep.hpp"
#include "fg/common/safe_subscriber.hpp"
#include "fg/tracker_sim/eval_scene.hpp"
#include "fglcm/camera_preview_t.hpp"
#include "fglcm/health_t.hpp"
#include "fglcm/object_pose_t.hpp"
#include "truth_message.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace fg::tracker_sim {
namespace {

std::string private_udpm_url(int offset) {
  const int port = 20000 + static_cast<int>((getpid() * 7 + offset) % 20000);
  return "udpm://239.255.76.67:" + std::to_string(port) + "?ttl=0";
}

pid_t spawn_tracker(const std::vector<std::string>& extra) {
  std::vector<std::string> args = {TRACKER_SIM_BIN, "--object", "cube", "--start", "A"};
  args.insert(args.end(), extra.begin(), extra.end());
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, TRACKER_SIM_BIN, nullptr, nullptr, argv.data(), environ) != 0) return -1;
  return pid;
}

int stop(pid_t pid) {
  kill(pid, SIGTERM);
  int status = 0;
  for (int i = 0; i < 100; ++i) {
    if (waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return -2;
}

// The scripted scene with face A toward hand -z as the start (the --start A prior), moving as scripted.
SceneTruth scene_at(const ScriptedMotion& motion, int64_t utime) {
  const auto frame = static_cast<int64_t>(std::floor(utime * 60.0 / 1e6));
  SceneTruth s = motion.at(frame);
  s.object_pose_H.linear() = s.object_pose_H.linear() * motion.at(0).object_pose_H.linear().transpose();
  s.object_pose_H.translation() = Eigen::Vector3d(0, 0, -0.13) + (s.object_pose_H.translation() - motion.at(0).object_pose_H.translation());
  return s;
}

TEST(TrackerProcess, RealTimePosesHealthAndBadInput) {
  const std::string url = private_udpm_url(1);
  Bus bus(url);
  SafeSubscriber<fglcm::object_pose_t> poses(bus, channels::kObjectPose);
  SafeSubscriber<fglcm::health_t> health(bus, channels::kHealth);
  SafeSubscriber<fglcm::camera_preview_t> preview(bus, channels::kCameraPreview);
  const pid_t pid = spawn_tracker({"--lcm-url", url, "--clock", "real", "--latency-ms", "30"});
  ASSERT_GT(pid, 0);
  const ScriptedMotion motion(3, 0.043);
  const auto t0 = std::chrono::steady_clock::now();
  int64_t step = 0;
  double worst_mm = 0;
  int tracked = 0;
  bool sent_bad = false;
  while (std::chrono::steady_clock::now() - t0 < std::chrono::milliseconds(3000)) {
    const int64_t now = std::chrono::duration_cast<std::chrono::microseconds>(
                            std::chrono::system_clock::now().time_since_epoch()).count();
    const int64_t rel = std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - t0).count();
    fglcm::sim_truth_t truth = testing::truth_message(scene_at(motion, rel), "cube", now, step++);
    if (!sent_bad && rel > 1500000) {
      sent_bad = true;
      const char junk[20] = {1, 2, 3, 4, 5};
      bus.publish_raw(channels::kSimTruth, junk, sizeof(junk));
      fglcm::sim_truth_t nan = truth;
      nan.object_orientation[0] = std::numeric_limits<double>::quiet_NaN();
      bus.publish(channels::kSimTruth, nan);
    }
    bus.publish(channels::kSimTruth, truth);
    fglcm::object_pose_t p;
    bus.wait_for(std::chrono::microseconds(5000));
    while (poses.take(&p)) {
      EXPECT_EQ(p.utime - p.capture_utime, 30000);
      if (p.tracking_state == fglcm::object_pose_t::STATE_TRACKING && rel > 1000000) {
        ++tracked;
        const Eigen::Vector3d est(p.position[0], p.position[1], p.position[2]);
        const Eigen::Vector3d gt = scene_at(motion, rel).object_pose_H.translation();
        worst_mm = std::max(worst_mm, 1000.0 * (est - gt).norm());
      }
    }
  }
  EXPECT_EQ(stop(pid), 0);
  // About 60 poses a second over 3 s (the first frames search), all valid (SafeSubscriber validated them).
  EXPECT_GT(poses.accepted(), 120);
  EXPECT_LT(poses.accepted(), 200);
  EXPECT_EQ(poses.rejected(), 0);
  EXPECT_GT(tracked, 40);
  EXPECT_LT(worst_mm, 10.0);  // loose: wall-clock truth timing jitters by a frame
  EXPECT_GT(preview.accepted(), 5);
  ASSERT_TRUE(health.has_message());
  EXPECT_EQ(health.latest().process, fglcm::health_t::PROC_TRACKER);
  bool saw_rejects = false;
  // The last health messages carry the cumulative reject count (junk + NaN).
  saw_rejects = health.latest().messages_rejected >= 2;
  EXPECT_TRUE(saw_rejects) << "messages_rejected=" << health.latest().messages_rejected;
}

TEST(TrackerProcess, LockstepParticipantIsDeterministic) {
  const std::string url = private_udpm_url(2);
  Bus bus(url);
  SafeSubscriber<fglcm::object_pose_t> poses(bus, channels::kObjectPose);
  std::vector<fglcm::object_pose_t> got;
  poses.set_callback([&](const fglcm::object_pose_t& p) { got.push_back(p); });
  const pid_t pid = spawn_tracker({"--lcm-url", url, "--clock", "sim", "--latency-ms", "35", "--preview-hz", "0"});
  ASSERT_GT(pid, 0);
  LockstepMasterOptions mo;
  mo.participants = {fglcm::health_t::PROC_TRACKER};
  mo.startup_timeout_s = 20.0;
  LockstepMaster master(bus, mo);
  const ScriptedMotion motion(3, 0.043);
  int64_t utime = 0;
  int64_t next = 0;
  for (int64_t k = 0; k < 400 && utime < 1500000; ++k) {
    utime = next;
    bus.publish(channels::kSimTruth, testing::truth_message(scene_at(motion, utime), "cube", utime, k));
    const auto r = master.tick(utime, k, utime + 5000);
    ASSERT_FALSE(r.stopped);
    ASSERT_TRUE(r.dropped.empty());
    next = std::min(utime + 5000, r.earliest_due_utime);
  }
  EXPECT_EQ(stop(pid), 0);
  // A frame at every k/60 s of simulated time (the very first tick may come before any truth), captured at
  // the truth's time, published 35 ms later.
  ASSERT_GE(got.size(), 85U);
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].frame_seq, static_cast<int64_t>(i));
    EXPECT_EQ(got[i].utime - got[i].capture_utime, 35000);
    if (i > 0) {
      EXPECT_NEAR(static_cast<double>(got[i].capture_utime - got[i - 1].capture_utime), 1e6 / 60.0, 5000.0);
    }
  }
  const auto& last = got.back();
  EXPECT_EQ(last.tracking_state, fglcm::object_pose_t::STATE_TRACKING);
  const Eigen::Vector3d est(last.position[0], last.position[1], last.position[2]);
  EXPECT_LT(1000.0 * (est - scene_at(motion, last.capture_utime).object_pose_H.translation()).norm(), 1.5);
}

}  // namespace
}  // namespace fg::tracker_sim
