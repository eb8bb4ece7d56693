#include "fg/controller/trajectories.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "fg/controller/scoring.hpp"
#include "fglcm/plan_t.hpp"
#include "time_panel.hpp"

namespace fg::controller {
namespace {

constexpr double kDeg = M_PI / 180.0;

bool parse_number(const std::string& s, double* v) {
  if (s.empty()) return false;
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && std::isfinite(*v);
}

}  // namespace

RunTrajectory read_run_trajectory(const std::string& run_dir) {
  const std::string path = run_dir + "/trajectory.csv";
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot read " + path);
  RunTrajectory r;
  r.label = std::filesystem::path(run_dir).filename().string();
  if (r.label.empty()) r.label = std::filesystem::path(run_dir).parent_path().filename().string();
  std::string line;
  std::getline(f, line);  // header
  if (line.rfind("t_s,", 0) != 0) throw std::runtime_error(path + ": not a trajectory table (header '" + line + "')");
  std::vector<Eigen::Quaterniond> q;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  for (int n = 2; std::getline(f, line); ++n) {
    if (line.empty()) continue;
    std::vector<std::string> c;
    std::stringstream ss(line);
    for (std::string field; std::getline(ss, field, ',');) c.push_back(field);
    double v[10];
    bool ok = c.size() >= 10;
    for (int k = 0; ok && k < 10; ++k) ok = parse_number(c[static_cast<size_t>(k)], &v[k]);
    if (!ok) throw std::runtime_error(path + ":" + std::to_string(n) + ": malformed line");
    if (!r.t.empty() && v[0] < r.t.back()) throw std::runtime_error(path + ":" + std::to_string(n) + ": time goes back");
    // write_trajectory_csv's angles: R = Rz(yaw) Ry(pitch) Rx(roll).
    q.push_back(Eigen::AngleAxisd(v[6] * kDeg, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(v[5] * kDeg, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(v[4] * kDeg, Eigen::Vector3d::UnitX()));
    const Eigen::Vector3d p(v[7], v[8], v[9]);
    if (r.t.empty()) first = p;
    r.t.push_back(v[0]);
    r.pos.push_back(p - first);
    r.mode.push_back(static_cast<int>(v[2]));
  }
  if (r.t.empty()) throw std::runtime_error(path + ": no samples");
  r.rpy = continuous_rpy_deg(q);
  r.q = std::move(q);
  return r;
}

RunTrajectory mean_trajectory(const std::vector<RunTrajectory>& runs, double dt) {
  if (!(dt > 0.0)) throw std::invalid_argument("mean_trajectory: dt must be > 0");
  RunTrajectory m;
  m.label = "mean";
  if (runs.empty()) return m;
  double end = runs.front().t.back();
  for (const auto& r : runs) end = std::min(end, r.t.back());
  std::vector<size_t> at(runs.size(), 0);
  for (int k = 0;; ++k) {
    const double t = k * dt;
    if (t > end + 1e-9) break;
    Eigen::Vector4d qs = Eigen::Vector4d::Zero();
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (size_t i = 0; i < runs.size(); ++i) {
      const auto& r = runs[i];
      while (at[i] + 1 < r.t.size() && r.t[at[i] + 1] <= t) ++at[i];
      Eigen::Vector4d c = r.q[at[i]].coeffs();
      if (i > 0 && c.dot(runs[0].q[at[0]].coeffs()) < 0.0) c = -c;  // q and -q are one orientation
      qs += c;
      p += r.pos[at[i]];
    }
    Eigen::Quaterniond q(qs(3), qs(0), qs(1), qs(2));
    q = qs.norm() > 1e-9 ? q.normalized() : runs[0].q[at[0]];  // (opposite orientations: no mean)
    m.t.push_back(t);
    m.q.push_back(q);
    m.pos.push_back(p / static_cast<double>(runs.size()));
    m.mode.push_back(fglcm::plan_t::MODE_NONE);
  }
  m.rpy = continuous_rpy_deg(m.q);
  return m;
}

bool plot_run_trajectories(const std::vector<RunTrajectory>& runs, const std::string& png_path,
                           const std::string& title, double* mean_until_s) {
  if (mean_until_s != nullptr) *mean_until_s = -1.0;
  const int W = 1400, H = 930, left = 90, right = 30, top = 50, gap = 60;
  const int panel_h = (H - top - gap - 80) / 2;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(img, title, {left, 32}, cv::FONT_HERSHEY_SIMPLEX, 0.8, {0, 0, 0}, 2, cv::LINE_AA);
  if (runs.empty()) {
    cv::putText(img, "no runs", {left, 120}, cv::FONT_HERSHEY_SIMPLEX, 0.8, {0, 0, 200}, 2);
    return cv::imwrite(png_path, img);
  }
  const RunTrajectory mean = runs.size() > 1 ? mean_trajectory(runs, 0.05) : RunTrajectory{};
  // Each run's angles drawn as the triple (of the two that name an orientation, each modulo 360 deg)
  // nearest the midpoint of its last drawn sample and the mean at that time: continuous, and one
  // orientation not drawn 360 deg or a pitch-90 flip away from the others (by continuity alone, one
  // run of eight ended 180 deg off in roll and yaw; nearest the mean alone, runs flipped back and forth
  // near pitch 90).
  std::vector<std::vector<Eigen::Vector3d>> near(runs.size());
  for (size_t i = 0; i < runs.size(); ++i) {
    if (mean.t.empty()) {
      near[i] = runs[i].rpy;
      continue;
    }
    size_t j = 0;
    for (size_t s = 0; s < runs[i].t.size(); ++s) {
      while (j + 1 < mean.t.size() && mean.t[j + 1] <= runs[i].t[s]) ++j;
      const Eigen::Vector3d& m = mean.rpy[j];
      const Eigen::Vector3d ref = near[i].empty() ? m : 0.5 * (near[i].back() + m);
      near[i].push_back(rpy_deg_near(runs[i].q[s], ref));
    }
  }
  double t_end = 1e-3;
  for (const auto& r : runs) t_end = std::max(t_end, r.t.back());
  const cv::Scalar colours[3] = {{40, 40, 220}, {40, 160, 40}, {220, 90, 30}};  // BGR: x/roll red, y green, z blue
  auto faint = [](const cv::Scalar& c) { return cv::Scalar(0.35 * c[0] + 165, 0.35 * c[1] + 165, 0.35 * c[2] + 165); };
  using Series = std::vector<Eigen::Vector3d>;
  // series[i]: run i's values; mean_series: the mean's (empty with one run).
  auto panel = [&](int y0, const char* ylabel, const char* names[3], const std::vector<const Series*>& series,
                   const Series& mean_series) {
    double lo = 1e9, hi = -1e9;
    for (const Series* s : series) {
      for (const auto& v : *s) {
        lo = std::min(lo, v.minCoeff());
        hi = std::max(hi, v.maxCoeff());
      }
    }
    const TimePanel P = make_time_panel(left, W - right, y0, y0 + panel_h, lo, hi, t_end);
    draw_panel_frame(img, P, ylabel);
    auto draw = [&](const std::vector<double>& t, const Series& s, int k, const cv::Scalar& c, int width) {
      for (size_t i = 1; i < s.size(); ++i) {
        cv::line(img, {P.X(t[i - 1]), P.Y(s[i - 1][k])}, {P.X(t[i]), P.Y(s[i][k])}, c, width, cv::LINE_AA);
      }
    };
    for (int k = 0; k < 3; ++k) {
      for (size_t i = 0; i < runs.size(); ++i) {
        draw(runs[i].t, *series[i], k, runs.size() > 1 ? faint(colours[k]) : colours[k], runs.size() > 1 ? 1 : 2);
      }
      if (!mean.t.empty()) draw(mean.t, mean_series, k, colours[k], 3);
      cv::putText(img, names[k], {P.x1 - 260 + 85 * k, y0 + 20}, cv::FONT_HERSHEY_SIMPLEX, 0.55, colours[k], 2,
                  cv::LINE_AA);
    }
    draw_time_ticks(img, P);
  };
  std::vector<const Series*> angles, positions;
  for (size_t i = 0; i < runs.size(); ++i) {
    angles.push_back(&near[i]);
    positions.push_back(&runs[i].pos);
  }
  const char* ang[3] = {"roll", "pitch", "yaw"};
  const char* pos[3] = {"x", "y", "z"};
  panel(top + 20, "orientation, deg (truth)", ang, angles, mean.rpy);
  panel(top + 20 + panel_h + gap, "position change since the start, mm (truth)", pos, positions, mean.pos);
  if (mean_until_s != nullptr) *mean_until_s = mean.t.empty() ? -1.0 : mean.t.back();
  char foot[160];
  if (runs.size() > 1) {
    std::snprintf(foot, sizeof foot, "%zu runs, thin; their mean thick, up to the end of the shortest (%.1f s)",
                  runs.size(), mean.t.empty() ? 0.0 : mean.t.back());
  } else {
    std::snprintf(foot, sizeof foot, "1 run");
  }
  cv::putText(img, foot, {left, H - 12}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {60, 60, 60}, 1, cv::LINE_AA);
  return cv::imwrite(png_path, img);
}

}  // namespace fg::controller
