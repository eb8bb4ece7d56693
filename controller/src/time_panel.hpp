// Internal to fg::scoring: the frame of one time-series panel of the trajectory plots (box, value grid
// and labels, time ticks), shared by plot_trajectory (one run) and plot_run_trajectories (several).
#pragma once

#include <cstdio>

#include <opencv2/imgproc.hpp>

#include "fg/controller/scoring.hpp"

namespace fg::controller {

struct TimePanel {
  int x0, x1, y0, y1;  // pixel box
  double lo, hi;       // value range (padded by frame())
  double t_end;        // s at x1
  int X(double t) const { return x0 + static_cast<int>((x1 - x0) * t / t_end); }
  int Y(double v) const { return y1 - static_cast<int>((y1 - y0) * (v - lo) / (hi - lo)); }
};

// Pads [lo, hi] (at least 1 wide, 5 % each side) and returns the panel's geometry.
inline TimePanel make_time_panel(int x0, int x1, int y0, int y1, double lo, double hi, double t_end) {
  if (hi - lo < 1.0) {
    hi += 0.5;
    lo -= 0.5;
  }
  const double pad = 0.05 * (hi - lo);
  return TimePanel{x0, x1, y0, y1, lo - pad, hi + pad, t_end};
}

// The box, the value grid with its labels and the y label; draw the series after (over the grid).
inline void draw_panel_frame(cv::Mat& img, const TimePanel& p, const char* ylabel) {
  cv::rectangle(img, {p.x0, p.y0}, {p.x1, p.y1}, {0, 0, 0}, 1);
  int vdec = 0;
  for (const double v : nice_ticks(p.lo, p.hi, 5, &vdec)) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.*f", vdec, v);
    cv::line(img, {p.x0, p.Y(v)}, {p.x1, p.Y(v)}, {225, 225, 225}, 1);
    cv::putText(img, buf, {8, p.Y(v) + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1, cv::LINE_AA);
  }
  cv::putText(img, ylabel, {8, p.y0 - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.55, {0, 0, 0}, 1, cv::LINE_AA);
}

// The time ticks under the box.
inline void draw_time_ticks(cv::Mat& img, const TimePanel& p) {
  int tdec = 0;
  for (const double t : nice_ticks(0.0, p.t_end, 10, &tdec)) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.*f s", tdec, t);
    cv::line(img, {p.X(t), p.y1}, {p.X(t), p.y1 + 4}, {0, 0, 0}, 1);
    cv::putText(img, buf, {p.X(t) - 15, p.y1 + 18}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1, cv::LINE_AA);
  }
}

}  // namespace fg::controller
