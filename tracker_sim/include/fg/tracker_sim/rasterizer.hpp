// A CPU z-buffer over a region of interest. Hand-written rather than OpenCV (which has no depth-tested
// triangle fill) or an OpenGL context (none headless here, and a GPU round trip costs more than the ~100 us this
// takes on a 5,000-triangle object in a 150 px ROI): perspective-correct depth by interpolating 1/Z linearly in
// screen space, nearest Z kept per pixel, and a per-pixel id (item << 20 | triangle) for deferred shading.
#pragma once

#include "fg/tracker_sim/camera.hpp"

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <cstdint>
#include <limits>
#include <vector>

namespace fg::tracker_sim {

constexpr int kTriangleBits = 20;
constexpr int kTriangleMask = (1 << kTriangleBits) - 1;
constexpr int kMaxItems = 1 << (31 - kTriangleBits);
constexpr float kEmptyDepth = std::numeric_limits<float>::infinity();

class ZBuffer {
 public:
  // Full-image backing store; only the ROI is cleared and drawn each frame.
  void reset(const PinholeCamera& cam, const cv::Rect& roi);

  // Draws triangles whose vertices are in the camera frame (m). Triangles with a vertex nearer than near_m are
  // dropped (nothing the camera sees comes that close). cull_back drops triangles facing away from the camera.
  // Returns the number of triangles that reached the pixel loop.
  int draw(const std::vector<Eigen::Vector3f>& vertices_C, const std::vector<Eigen::Vector3i>& triangles, int item,
           bool cull_back, float near_m = 0.02F);

  [[nodiscard]] const cv::Rect& roi() const { return roi_; }
  [[nodiscard]] const PinholeCamera& camera() const { return cam_; }
  // Full-image matrices; only pixels inside roi() are meaningful.
  [[nodiscard]] const cv::Mat1f& depth() const { return depth_; }  // m, kEmptyDepth = nothing drawn
  [[nodiscard]] const cv::Mat1i& id() const { return id_; }        // -1 = nothing drawn
  // Perspective-correct barycentric weights (b1, b2) of the drawn triangle's 2nd and 3rd vertex per pixel
  // (b0 = 1 - b1 - b2): what deferred shading needs, computed once when the depth test passes.
  [[nodiscard]] const cv::Mat2f& bary() const { return bary_; }

 private:
  PinholeCamera cam_;
  cv::Rect roi_;
  cv::Mat1f depth_;
  cv::Mat1i id_;
  cv::Mat2f bary_;
  std::vector<Eigen::Vector3f> screen_;  // x, y (px), 1/z per vertex
};

// Perspective-correct barycentric coordinates of pixel (u, v) in a camera-frame triangle (a, b, c).
Eigen::Vector3f pixel_barycentric(const PinholeCamera& cam, float u, float v, const Eigen::Vector3f& a,
                                  const Eigen::Vector3f& b, const Eigen::Vector3f& c);

}  // namespace fg::tracker_sim
