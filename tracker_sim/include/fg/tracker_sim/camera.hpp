// Pinhole intrinsics and camera placement for the synthetic D415. Camera frame C follows OpenCV: x right,
// y down, z forward (optical axis). Poses are written T_A_B: maps coordinates in B to coordinates in A.
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

namespace fg::tracker_sim {

struct PinholeCamera {
  int width = 640;   // px
  int height = 480;  // px
  double fx = 0;     // px
  double fy = 0;     // px
  double cx = 0;     // px
  double cy = 0;     // px

  // Square pixels, principal point at the image centre, focal length from the horizontal field of view.
  static PinholeCamera from_hfov(int width, int height, double hfov_deg);
  // Same field of view at a different resolution (for the low-resolution monitoring preview).
  [[nodiscard]] PinholeCamera scaled(double factor) const;
  [[nodiscard]] cv::Rect full() const { return {0, 0, width, height}; }
};

// Where the camera sits relative to the hand frame H: on a sphere of radius `distance_m` around `target_H`,
// at azimuth (about H's z, from H's x) and elevation (negative = below the target), looking at the target,
// image "down" as close to H's -z (gravity) as the view allows.
struct CameraPlacement {
  Eigen::Vector3d target_H{0.0, 0.0, -0.10};  // m
  double distance_m = 0.40;                   // m
  double azimuth_deg = 35.0;                  // deg
  double elevation_deg = -30.0;               // deg
};

// Pose of the camera in H (T_H_C) for a placement. Throws std::invalid_argument on a degenerate placement.
Eigen::Isometry3d camera_pose_in_hand(const CameraPlacement& placement);

// Projects camera-frame point p; returns false when p is behind the camera (z <= 1 mm).
inline bool project(const PinholeCamera& cam, const Eigen::Vector3d& p, Eigen::Vector2d& uv) {
  if (p.z() <= 1e-3) return false;
  uv = {cam.fx * p.x() / p.z() + cam.cx, cam.fy * p.y() / p.z() + cam.cy};
  return true;
}

// Pixel rectangle covering a sphere (centre in the camera frame, radius) plus a margin, clipped to the image.
// Empty when the sphere is behind the camera or entirely off the image.
cv::Rect sphere_roi(const PinholeCamera& cam, const Eigen::Vector3d& centre_C, double radius_m, int margin_px);

}  // namespace fg::tracker_sim
