#include "fg/common/cube_faces.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace fg {

const std::array<CubeFace, 6>& cube_faces() {
  using V = Eigen::Vector3d;
  static const std::array<CubeFace, 6> kFaces = {{
      {'A', V(0, 0, -1), V(1, 0, 0)},
      {'B', V(1, 0, 0), V(0, 0, 1)},
      {'C', V(0, 1, 0), V(0, 0, 1)},
      {'D', V(-1, 0, 0), V(0, 0, 1)},
      {'E', V(0, -1, 0), V(0, 0, 1)},
      {'F', V(0, 0, 1), V(-1, 0, 0)},
  }};
  return kFaces;
}

std::optional<int> cube_face_index(char letter) {
  const char c = static_cast<char>(std::toupper(static_cast<unsigned char>(letter)));
  if (c < 'A' || c > 'F') return std::nullopt;
  return c - 'A';
}

Eigen::Quaterniond cube_face_orientation(int index) {
  if (index < 0 || index > 5) throw std::out_of_range("cube face index must be 0..5");
  const CubeFace& f = cube_faces()[static_cast<size_t>(index)];
  // R maps body to hand: R * normal = -z_hand, R * up = +x_hand.
  Eigen::Matrix3d body;   // columns: normal, up, normal x up
  Eigen::Matrix3d hand;   // their images
  body.col(0) = f.normal;
  body.col(1) = f.up;
  body.col(2) = f.normal.cross(f.up);
  hand.col(0) = Eigen::Vector3d(0, 0, -1);
  hand.col(1) = Eigen::Vector3d(1, 0, 0);
  hand.col(2) = hand.col(0).cross(hand.col(1));
  const Eigen::Matrix3d r = hand * body.transpose();
  return Eigen::Quaterniond(r).normalized();
}

int cube_face_down(const Eigen::Quaterniond& q, double* angle_from_down) {
  int best = 0;
  double best_dot = -2.0;
  for (int i = 0; i < 6; ++i) {
    const double d = -(q * cube_faces()[static_cast<size_t>(i)].normal).z();
    if (d > best_dot) {
      best_dot = d;
      best = i;
    }
  }
  if (angle_from_down != nullptr) *angle_from_down = std::acos(std::clamp(best_dot, -1.0, 1.0));
  return best;
}

double resting_tilt(const Eigen::Quaterniond& q, bool cube) {
  double a = 0.0;
  if (cube) {
    cube_face_down(q, &a);
    return a;
  }
  return std::acos(std::clamp((q.normalized() * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0));
}

std::string start_tilt_problem(const Eigen::Quaterniond& q, const std::string& object) {
  const bool cube = object == "cube";
  const double tilt = resting_tilt(q, cube);
  if (tilt <= kMaxStartTiltDeg * M_PI / 180.0) return "";
  char buf[200];
  std::snprintf(buf, sizeof buf, "the %s starts resting on a stand, %s: tilted %.1f deg on the stand (at most %.0f, any yaw)",
                object.c_str(), cube ? "a face down" : "upright", tilt * 180.0 / M_PI, kMaxStartTiltDeg);
  return buf;
}

}  // namespace fg
