// 3D convex hull by incremental construction (add a point, remove the faces it sees, close the horizon).
// Hand-written because Debian bookworm ships qhull's runtime but not its development files (libqhull-dev
// is absent), and MuJoCo's internal qhull is not exported. O(n * faces): meant for the few hundred points
// of one convex piece, not for large clouds.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace fg::assets {

struct ConvexHull {
  std::vector<Eigen::Vector3d> vertices;       // hull vertices only
  std::vector<std::array<int, 3>> triangles;   // outward, counter-clockwise, indices into vertices
  double volume() const;
  Eigen::Vector3d centroid() const;            // centre of volume
  // True if p is inside or within `tol` (m) of the hull.
  bool contains(const Eigen::Vector3d& p, double tol = 0.0) const;
};

// Returns an empty hull if the points are fewer than 4 or (nearly) coplanar.
ConvexHull convex_hull(const std::vector<Eigen::Vector3d>& points, double eps = 1e-9);

// Picks at most `max_points` of `points` by farthest-point sampling, seeded by the extreme points along
// the principal axes (so the hull keeps its extent). Deterministic.
std::vector<Eigen::Vector3d> farthest_point_subset(const std::vector<Eigen::Vector3d>& points, int max_points);

}  // namespace fg::assets
