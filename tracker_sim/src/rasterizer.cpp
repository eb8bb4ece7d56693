// CPU z-buffer (see rasterizer.hpp for why it is hand-written).
#include "fg/tracker_sim/rasterizer.hpp"

#include <algorithm>
#include <cmath>

namespace fg::tracker_sim {

void ZBuffer::reset(const PinholeCamera& cam, const cv::Rect& roi) {
  if (depth_.rows != cam.height || depth_.cols != cam.width) {
    depth_.create(cam.height, cam.width);
    id_.create(cam.height, cam.width);
    bary_.create(cam.height, cam.width);
    depth_.setTo(kEmptyDepth);
    id_.setTo(-1);
  } else if (roi_.area() > 0) {
    depth_(roi_).setTo(kEmptyDepth);
    id_(roi_).setTo(-1);
  }
  cam_ = cam;
  roi_ = roi & cam.full();
}

int ZBuffer::draw(const std::vector<Eigen::Vector3f>& V, const std::vector<Eigen::Vector3i>& T, int item,
                  bool cull_back, float near_m) {
  if (roi_.area() <= 0) return 0;
  const auto fx = static_cast<float>(cam_.fx);
  const auto fy = static_cast<float>(cam_.fy);
  const auto cx = static_cast<float>(cam_.cx);
  const auto cy = static_cast<float>(cam_.cy);
  screen_.resize(V.size());
  for (size_t i = 0; i < V.size(); ++i) {
    const float iz = V[i].z() > near_m ? 1.0F / V[i].z() : -1.0F;
    screen_[i] = {fx * V[i].x() * iz + cx, fy * V[i].y() * iz + cy, iz};
  }
  const float rx0 = static_cast<float>(roi_.x);
  const float ry0 = static_cast<float>(roi_.y);
  const float rx1 = static_cast<float>(roi_.x + roi_.width - 1);
  const float ry1 = static_cast<float>(roi_.y + roi_.height - 1);
  const int tag = item << kTriangleBits;
  int drawn = 0;
  for (size_t t = 0; t < T.size(); ++t) {
    const Eigen::Vector3i& tri = T[t];
    const Eigen::Vector3f& a = screen_[static_cast<size_t>(tri[0])];
    const Eigen::Vector3f& b = screen_[static_cast<size_t>(tri[1])];
    const Eigen::Vector3f& c = screen_[static_cast<size_t>(tri[2])];
    if (a.z() <= 0 || b.z() <= 0 || c.z() <= 0) continue;
    if (cull_back) {
      const Eigen::Vector3f& A = V[static_cast<size_t>(tri[0])];
      const Eigen::Vector3f n = (V[static_cast<size_t>(tri[1])] - A).cross(V[static_cast<size_t>(tri[2])] - A);
      if (n.dot(A) >= 0) continue;
    }
    float minx = std::min({a.x(), b.x(), c.x()});
    float maxx = std::max({a.x(), b.x(), c.x()});
    float miny = std::min({a.y(), b.y(), c.y()});
    float maxy = std::max({a.y(), b.y(), c.y()});
    if (maxx < rx0 || minx > rx1 || maxy < ry0 || miny > ry1) continue;
    const float area = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
    if (std::abs(area) < 1e-12F) continue;
    const float inv_area = 1.0F / area;
    const int x0 = static_cast<int>(std::ceil(std::max(minx, rx0)));
    const int x1 = static_cast<int>(std::floor(std::min(maxx, rx1)));
    const int y0 = static_cast<int>(std::ceil(std::max(miny, ry0)));
    const int y1 = static_cast<int>(std::floor(std::min(maxy, ry1)));
    if (x0 > x1 || y0 > y1) continue;
    ++drawn;
    // Normalised edge functions: w_k(x, y) = barycentric weight of vertex k; linear in x and y.
    const float e0x = (b.y() - c.y()) * inv_area;
    const float e1x = (c.y() - a.y()) * inv_area;
    const auto fx0 = static_cast<float>(x0);
    const int tri_id = tag | static_cast<int>(t);
    const float eps = -1e-5F;
    for (int y = y0; y <= y1; ++y) {
      const auto fy0 = static_cast<float>(y);
      float w0 = ((b.x() - fx0) * (c.y() - fy0) - (b.y() - fy0) * (c.x() - fx0)) * inv_area;
      float w1 = ((c.x() - fx0) * (a.y() - fy0) - (c.y() - fy0) * (a.x() - fx0)) * inv_area;
      float* drow = depth_.ptr<float>(y);
      int* irow = id_.ptr<int>(y);
      cv::Vec2f* brow = bary_.ptr<cv::Vec2f>(y);
      for (int x = x0; x <= x1; ++x, w0 += e0x, w1 += e1x) {
        const float w2 = 1.0F - w0 - w1;
        if (w0 < eps || w1 < eps || w2 < eps) continue;
        const float iz = w0 * a.z() + w1 * b.z() + w2 * c.z();
        const float z = 1.0F / iz;
        if (z < drow[x]) {
          drow[x] = z;
          irow[x] = tri_id;
          brow[x] = cv::Vec2f(w1 * b.z() * z, w2 * c.z() * z);
        }
      }
    }
  }
  return drawn;
}

Eigen::Vector3f pixel_barycentric(const PinholeCamera& cam, float u, float v, const Eigen::Vector3f& A,
                                  const Eigen::Vector3f& B, const Eigen::Vector3f& C) {
  // Intersect the pixel ray with the triangle's plane, then take barycentrics of the 3D hit point: exact and
  // perspective-correct by construction.
  const Eigen::Vector3f ray(static_cast<float>((u - cam.cx) / cam.fx), static_cast<float>((v - cam.cy) / cam.fy), 1.0F);
  const Eigen::Vector3f e1 = B - A;
  const Eigen::Vector3f e2 = C - A;
  const Eigen::Vector3f n = e1.cross(e2);
  const float denom = n.dot(ray);
  if (std::abs(denom) < 1e-12F) return {1.0F / 3, 1.0F / 3, 1.0F / 3};
  const Eigen::Vector3f p = ray * (n.dot(A) / denom);
  const Eigen::Vector3f d = p - A;
  const float nn = n.squaredNorm();
  const float b1 = d.cross(e2).dot(n) / nn;
  const float b2 = e1.cross(d).dot(n) / nn;
  return {1.0F - b1 - b2, b1, b2};
}

}  // namespace fg::tracker_sim
