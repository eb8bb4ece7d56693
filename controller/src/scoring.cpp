#include "fg/controller/scoring.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <stdexcept>

#include <lcm/lcm-cpp.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "fg/common/channels.hpp"
#include "fg/common/log_event.hpp"
#include "fg/common/geometry.hpp"
#include "fglcm/controller_status_t.hpp"
#include "fglcm/object_pose_t.hpp"
#include "fglcm/plan_t.hpp"
#include "time_panel.hpp"
#include "fglcm/sim_truth_t.hpp"

namespace fg::controller {
namespace {
constexpr double kRad2Deg = 180.0 / M_PI;

double median(std::vector<double> v) {
  if (v.empty()) return -1.0;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

struct TruthAt {
  int64_t utime;
  Eigen::Quaterniond r;
  Eigen::Vector3d t;
};

// Extrinsic X-Y-Z roll/pitch/yaw, deg (the planner's convention).
Eigen::Vector3d rpy_deg(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d r = q.toRotationMatrix();
  const double pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  const double roll = std::atan2(r(2, 1), r(2, 2));
  const double yaw = std::atan2(r(1, 0), r(0, 0));
  return Eigen::Vector3d(roll, pitch, yaw) * kRad2Deg;
}

// The representative of a (deg) nearest prev, modulo 360.
double unwrap_near(double a, double prev) { return a - 360.0 * std::round((a - prev) / 360.0); }

Eigen::Vector3d unwrap_near(const Eigen::Vector3d& a, const Eigen::Vector3d& prev) {
  return Eigen::Vector3d(unwrap_near(a.x(), prev.x()), unwrap_near(a.y(), prev.y()), unwrap_near(a.z(), prev.z()));
}

// Of the two triples that name the orientation a, the one nearest prev (each angle unwrapped).
Eigen::Vector3d nearest_rpy(const Eigen::Vector3d& a, const Eigen::Vector3d& prev) {
  const Eigen::Vector3d one = unwrap_near(a, prev);
  const Eigen::Vector3d other = unwrap_near(Eigen::Vector3d(a.x() + 180.0, 180.0 - a.y(), a.z() + 180.0), prev);
  return (other - prev).cwiseAbs().sum() < (one - prev).cwiseAbs().sum() ? other : one;
}

}  // namespace

Eigen::Vector3d rpy_deg_near(const Eigen::Quaterniond& q, const Eigen::Vector3d& near_deg) {
  return nearest_rpy(rpy_deg(q), near_deg);
}

std::vector<Eigen::Vector3d> continuous_rpy_deg(const std::vector<Eigen::Quaterniond>& q) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(q.size());
  for (const auto& r : q) out.push_back(out.empty() ? rpy_deg(r) : nearest_rpy(rpy_deg(r), out.back()));
  return out;
}

Score score_log(const std::string& log_path, const std::vector<Goal>& goals) {
  lcm::LogFile log(log_path, "r");
  if (!log.good()) throw std::runtime_error("cannot read LCM log '" + log_path + "'");
  Score s;
  std::vector<TruthAt> truth;
  std::vector<fglcm::object_pose_t> poses;
  std::vector<fglcm::controller_status_t> status;
  int64_t first_status_wall = 0, last_status_wall = 0;  // log receive times, microseconds
  for (const lcm::LogEvent* e = log.readNextEvent(); e != nullptr; e = log.readNextEvent()) {
    if (e->channel == channels::kSimTruth) {
      fglcm::sim_truth_t m;
      if (!fg::decode_exact(*e, &m)) continue;
      truth.push_back({m.utime, quat_from_wxyz(m.object_orientation), vec_from(m.object_position)});
      s.dropped = s.dropped || m.object_dropped;
    } else if (e->channel == channels::kObjectPose) {
      fglcm::object_pose_t m;
      if (fg::decode_exact(*e, &m) && m.tracking_state == fglcm::object_pose_t::STATE_TRACKING) poses.push_back(m);
    } else if (e->channel == channels::kControllerStatus) {
      fglcm::controller_status_t m;
      if (fg::decode_exact(*e, &m)) {
        status.push_back(m);
        if (first_status_wall == 0) first_status_wall = e->timestamp;
        last_status_wall = e->timestamp;
      }
    }
  }
  s.n_truth = static_cast<int64_t>(truth.size());
  s.n_poses = static_cast<int64_t>(poses.size());
  s.n_status = static_cast<int64_t>(status.size());
  auto by_time = [](const TruthAt& a, int64_t t) { return a.utime < t; };
  std::sort(truth.begin(), truth.end(), [](const TruthAt& a, const TruthAt& b) { return a.utime < b.utime; });
  auto truth_at = [&](int64_t t) -> const TruthAt* {
    if (truth.empty()) return nullptr;
    auto it = std::lower_bound(truth.begin(), truth.end(), t, by_time);
    if (it == truth.end()) return &truth.back();
    if (it != truth.begin() && (t - (it - 1)->utime) < (it->utime - t)) --it;
    return &*it;
  };

  // Tracker accuracy: each estimate against truth at its capture time.
  std::vector<double> err_deg, err_mm;
  for (const auto& p : poses) {
    const TruthAt* tr = truth_at(p.capture_utime);
    if (tr == nullptr || std::llabs(tr->utime - p.capture_utime) > 10000) continue;
    err_deg.push_back(quat_from_wxyz(p.orientation).angularDistance(tr->r) * kRad2Deg);
    err_mm.push_back((vec_from(p.position) - tr->t).norm() * 1e3);
  }
  s.tracker_err_deg = median(err_deg);
  s.tracker_err_mm = median(err_mm);

  for (const auto& g : goals) s.goals.push_back(GoalResult{g.label, false, -1.0, -1.0});
  if (status.empty() || truth.empty()) return s;
  const int64_t t0 = status.front().utime;
  s.total_time_s = (status.back().utime - t0) * 1e-6;
  s.wall_time_s = (last_status_wall - first_status_wall) * 1e-6;
  s.realtime_factor = s.wall_time_s > 0.0 ? s.total_time_s / s.wall_time_s : 0.0;
  const auto& last = status.back();
  s.n_actions = last.n_actions;
  s.n_regrasps = last.n_regrasps;
  s.n_recoveries = last.n_recoveries;
  s.overruns = last.overruns;
  s.last_phase = last.phase;
  s.stop_reason = last.stop_reason;

  size_t pose_i = 0;
  std::optional<Eigen::Vector3d> grasp_t;
  // The task ends when the controller first reports it done or stopped. The simulator runs on until the
  // launcher stops it, and pushes scheduled past the end still come (a random goal reached in 20 s with
  // pushes every 4 s until 33 s was scored 44 deg off, the last one after the end).
  const TruthAt* end_truth = nullptr;
  int prev_goal = 0;
  int8_t prev_phase = -1;
  for (const auto& st : status) {
    const TruthAt* tr = truth_at(st.utime);
    TrajectorySample smp;
    smp.t = (st.utime - t0) * 1e-6;
    smp.truth_r = tr->r;
    smp.truth_t = tr->t;
    while (pose_i < poses.size() && poses[pose_i].utime <= st.utime) ++pose_i;
    if (pose_i > 0) {
      smp.has_estimate = true;
      smp.est_r = quat_from_wxyz(poses[pose_i - 1].orientation);
      smp.est_t = vec_from(poses[pose_i - 1].position);
    }
    smp.phase = st.phase;
    if (st.phase == fglcm::controller_status_t::PHASE_HOLDING) {
      if (prev_phase != st.phase) ++s.holds;
      if (!s.samples.empty()) s.hold_time_s += smp.t - s.samples.back().t;
    }
    smp.mode = st.active_mode;
    smp.goal_index = st.goal_index;
    s.samples.push_back(smp);
    if (!grasp_t && st.phase == fglcm::controller_status_t::PHASE_ORIENT) grasp_t = tr->t;
    // A goal is reached when the controller moves to the next one, or finishes.
    const bool advanced = st.goal_index > prev_goal;
    const bool done = st.phase == fglcm::controller_status_t::PHASE_DONE && prev_phase != st.phase;
    if ((advanced || done) && !goals.empty()) {
      const int gi = advanced ? prev_goal : st.goal_index;
      if (gi >= 0 && gi < static_cast<int>(goals.size())) {
        auto& gr = s.goals[static_cast<size_t>(gi)];
        gr.reached = true;
        gr.reached_t = smp.t;
        // Judged in the state the controller judged it in: truth at the capture time of its newest estimate
        // (35-50 ms earlier). At the decision itself a push 84 ms before had already swung the cube 8-9 deg
        // on the pinch axle (scripts/fig9b.sh seeds 19 and 20, goal E), which no estimate had yet shown.
        const TruthAt* seen = pose_i > 0 ? truth_at(poses[pose_i - 1].capture_utime) : tr;
        gr.err_deg = seen->r.angularDistance(goals[static_cast<size_t>(gi)].orientation) * kRad2Deg;
      }
    }
    const bool finished = st.phase == fglcm::controller_status_t::PHASE_DONE ||
                          st.phase == fglcm::controller_status_t::PHASE_STOPPED;
    if (finished && end_truth == nullptr) end_truth = tr;
    prev_goal = st.goal_index;
    prev_phase = st.phase;
  }
  // A run cut off before its end (a crash, the launcher's time limit) is judged at its last truth.
  const TruthAt& end = end_truth != nullptr ? *end_truth : truth.back();
  if (!goals.empty()) {
    s.final_err_deg = end.r.angularDistance(goals.back().orientation) * kRad2Deg;
    for (size_t i = 0; i < goals.size(); ++i) {
      if (!s.goals[i].reached) s.goals[i].err_deg = end.r.angularDistance(goals[i].orientation) * kRad2Deg;
    }
    if (goals.back().position) {
      s.final_pos_err_mm = (end.t - *goals.back().position).norm() * 1e3;
    } else if (goals.back().offset && grasp_t) {
      // From where the grasp left the object, in y and z (the hand has no x translation; the controller
      // leaves x where it is).
      Eigen::Vector3d d = end.t - (*grasp_t + *goals.back().offset);
      d.x() = 0.0;
      s.final_pos_err_mm = d.norm() * 1e3;
    } else if (grasp_t) {
      s.final_pos_err_mm = (end.t - *grasp_t).norm() * 1e3;
    }
  }
  return s;
}

bool write_trajectory_csv(const Score& s, const std::string& csv_path) {
  std::ofstream f(csv_path);
  if (!f) return false;
  f << "t_s,phase,mode,goal_index,truth_roll_deg,truth_pitch_deg,truth_yaw_deg,truth_x_mm,truth_y_mm,truth_z_mm,"
       "est_roll_deg,est_pitch_deg,est_yaw_deg,est_x_mm,est_y_mm,est_z_mm\n";
  for (const auto& p : s.samples) {
    const Eigen::Vector3d a = rpy_deg(p.truth_r), x = p.truth_t * 1e3;
    f << p.t << "," << int(p.phase) << "," << int(p.mode) << "," << p.goal_index << "," << a.x() << "," << a.y()
      << "," << a.z() << "," << x.x() << "," << x.y() << "," << x.z();
    if (p.has_estimate) {
      const Eigen::Vector3d b = rpy_deg(p.est_r), y = p.est_t * 1e3;
      f << "," << b.x() << "," << b.y() << "," << b.z() << "," << y.x() << "," << y.y() << "," << y.z();
    } else {
      f << ",,,,,,";
    }
    f << "\n";
  }
  return static_cast<bool>(f);
}

std::vector<double> nice_ticks(double lo, double hi, int target, int* decimals) {
  std::vector<double> out;
  if (decimals != nullptr) *decimals = 0;
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo) || target < 1) return out;
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double r = raw / mag;  // 1..10: the round step nearest it
  const double step = (r < 1.5 ? 1.0 : r < 3.0 ? 2.0 : r < 7.0 ? 5.0 : 10.0) * mag;
  if (decimals != nullptr) *decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + 1e-9 * step; v += step) {
    out.push_back(std::abs(v) < 1e-9 * step ? 0.0 : v);  // no "-0"
  }
  return out;
}

bool plot_trajectory(const Score& s, const std::string& png_path, const std::string& title) {
  const int W = 1400, H = 930, left = 90, right = 30, top = 50, gap = 60;
  const int panel_h = (H - top - gap - 80) / 2;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(img, title, {left, 32}, cv::FONT_HERSHEY_SIMPLEX, 0.8, {0, 0, 0}, 2, cv::LINE_AA);
  if (s.samples.size() < 2) {
    cv::putText(img, "no controller samples in the log", {left, 120}, cv::FONT_HERSHEY_SIMPLEX, 0.8, {0, 0, 200}, 2);
    return cv::imwrite(png_path, img);
  }
  const double t_end = std::max(s.samples.back().t, 1e-3);
  // Continuous angle series: the truth's, and each estimate as the triple nearest the truth at its sample.
  std::vector<Eigen::Quaterniond> truth_q;
  truth_q.reserve(s.samples.size());
  for (const auto& p : s.samples) truth_q.push_back(p.truth_r);
  const std::vector<Eigen::Vector3d> rpy = continuous_rpy_deg(truth_q);
  std::vector<Eigen::Vector3d> rpy_e(s.samples.size());
  for (size_t i = 0; i < s.samples.size(); ++i) {
    rpy_e[i] = s.samples[i].has_estimate ? nearest_rpy(rpy_deg(s.samples[i].est_r), rpy[i]) : rpy[i];
  }
  const cv::Scalar colours[3] = {{40, 40, 220}, {40, 160, 40}, {220, 90, 30}};  // BGR: x/roll red, y green, z blue
  auto panel = [&](int y0, const char* ylabel, const char* names[3], auto value, auto value_est) {
    double lo = 1e9, hi = -1e9;
    for (size_t i = 0; i < s.samples.size(); ++i) {
      for (int k = 0; k < 3; ++k) {
        lo = std::min({lo, value(i)[k], value_est(i)[k]});
        hi = std::max({hi, value(i)[k], value_est(i)[k]});
      }
    }
    const TimePanel P = make_time_panel(left, W - right, y0, y0 + panel_h, lo, hi, t_end);
    const int x1 = P.x1, y1 = P.y1;
    auto X = [&P](double t) { return P.X(t); };
    auto Y = [&P](double v) { return P.Y(v); };
    // Mode shading.
    for (size_t i = 1; i < s.samples.size(); ++i) {
      cv::Scalar c;
      switch (s.samples[i].mode) {
        case fglcm::plan_t::MODE_ROT_Z: c = {250, 228, 205}; break;
        case fglcm::plan_t::MODE_ROT_X: c = {205, 232, 252}; break;
        case fglcm::plan_t::MODE_TRANS_Y:
        case fglcm::plan_t::MODE_TRANS_Z: c = {210, 245, 210}; break;
        default: continue;
      }
      cv::rectangle(img, {X(s.samples[i - 1].t), y0}, {X(s.samples[i].t) + 1, y1}, c, cv::FILLED);
    }
    draw_panel_frame(img, P, ylabel);
    for (int k = 0; k < 3; ++k) {
      for (size_t i = 1; i < s.samples.size(); ++i) {
        cv::line(img, {X(s.samples[i - 1].t), Y(value(i - 1)[k])}, {X(s.samples[i].t), Y(value(i)[k])}, colours[k], 2,
                 cv::LINE_AA);
        if (i % 3 == 0 && s.samples[i].has_estimate) {
          cv::circle(img, {X(s.samples[i].t), Y(value_est(i)[k])}, 1, colours[k], cv::FILLED);
        }
      }
      cv::putText(img, names[k], {x1 - 260 + 85 * k, y0 + 20}, cv::FONT_HERSHEY_SIMPLEX, 0.55, colours[k], 2,
                  cv::LINE_AA);
    }
    draw_time_ticks(img, P);
  };
  const char* ang[3] = {"roll", "pitch", "yaw"};
  const char* pos[3] = {"x", "y", "z"};
  panel(top + 20, "orientation, deg (truth line, estimate dots)", ang, [&](size_t i) { return rpy[i]; },
        [&](size_t i) { return rpy_e[i]; });
  const Eigen::Vector3d t_first = s.samples.front().truth_t;
  panel(top + 20 + panel_h + gap, "position change since the start, mm", pos,
        [&](size_t i) { return Eigen::Vector3d((s.samples[i].truth_t - t_first) * 1e3); },
        [&](size_t i) {
          return Eigen::Vector3d(((s.samples[i].has_estimate ? s.samples[i].est_t : s.samples[i].truth_t) - t_first) * 1e3);
        });
  cv::putText(img, "shading: blue = yaw mode, orange = roll mode, green = translation", {left, H - 12},
              cv::FONT_HERSHEY_SIMPLEX, 0.5, {60, 60, 60}, 1, cv::LINE_AA);
  return cv::imwrite(png_path, img);
}

}  // namespace fg::controller
