// Pinhole camera helpers and the camera placement around the hand.
#include "fg/tracker_sim/camera.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fg::tracker_sim {

PinholeCamera PinholeCamera::from_hfov(int width, int height, double hfov_deg) {
  if (width <= 0 || height <= 0 || !(hfov_deg > 1.0 && hfov_deg < 170.0))
    throw std::invalid_argument("camera: bad resolution or field of view");
  PinholeCamera c;
  c.width = width;
  c.height = height;
  c.fx = 0.5 * width / std::tan(0.5 * hfov_deg * M_PI / 180.0);
  c.fy = c.fx;
  c.cx = 0.5 * (width - 1);
  c.cy = 0.5 * (height - 1);
  return c;
}

PinholeCamera PinholeCamera::scaled(double factor) const {
  PinholeCamera c = *this;
  c.width = std::max(1, static_cast<int>(std::lround(width * factor)));
  c.height = std::max(1, static_cast<int>(std::lround(height * factor)));
  c.fx = fx * factor;
  c.fy = fy * factor;
  c.cx = (cx + 0.5) * factor - 0.5;
  c.cy = (cy + 0.5) * factor - 0.5;
  return c;
}

Eigen::Isometry3d camera_pose_in_hand(const CameraPlacement& p) {
  if (!(p.distance_m > 0.05 && p.distance_m < 5.0) || !p.target_H.allFinite() || !std::isfinite(p.azimuth_deg) ||
      !(std::abs(p.elevation_deg) < 89.0))
    throw std::invalid_argument("camera placement: distance must be 0.05..5 m and |elevation| < 89 deg");
  const double az = p.azimuth_deg * M_PI / 180.0;
  const double el = p.elevation_deg * M_PI / 180.0;
  const Eigen::Vector3d offset(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  const Eigen::Vector3d position = p.target_H + p.distance_m * offset;
  const Eigen::Vector3d z = -offset;  // optical axis toward the target
  Eigen::Vector3d y = Eigen::Vector3d(0, 0, -1) - z * z.dot(Eigen::Vector3d(0, 0, -1));
  y.normalize();
  const Eigen::Vector3d x = y.cross(z);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = y;
  T.linear().col(2) = z;
  T.translation() = position;
  return T;
}

cv::Rect sphere_roi(const PinholeCamera& cam, const Eigen::Vector3d& c, double r, int margin_px) {
  if (!(c.z() > r + 1e-3) || !c.allFinite()) return {};
  // Bound the projected disc conservatively by projecting with the nearest depth.
  const double zn = c.z() - r;
  const double u = cam.fx * c.x() / c.z() + cam.cx;
  const double v = cam.fy * c.y() / c.z() + cam.cy;
  const double ru = cam.fx * r / zn * (1.0 + std::abs(c.x()) / c.z());
  const double rv = cam.fy * r / zn * (1.0 + std::abs(c.y()) / c.z());
  const double x0 = std::floor(u - ru) - margin_px;
  const double y0 = std::floor(v - rv) - margin_px;
  const double x1 = std::ceil(u + ru) + margin_px + 1;
  const double y1 = std::ceil(v + rv) + margin_px + 1;
  const int ix0 = static_cast<int>(std::clamp(x0, 0.0, static_cast<double>(cam.width)));
  const int iy0 = static_cast<int>(std::clamp(y0, 0.0, static_cast<double>(cam.height)));
  const int ix1 = static_cast<int>(std::clamp(x1, 0.0, static_cast<double>(cam.width)));
  const int iy1 = static_cast<int>(std::clamp(y1, 0.0, static_cast<double>(cam.height)));
  if (ix1 <= ix0 || iy1 <= iy0) return {};
  return {ix0, iy0, ix1 - ix0, iy1 - iy0};
}

}  // namespace fg::tracker_sim
