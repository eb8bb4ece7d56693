// Solid voxelisation of a triangle mesh and what it gives: mass properties that do not depend on the
// mesh being watertight, and the cells a convex decomposition clusters.
//
// A voxel centre is inside when the signed crossing count (winding number) of an axis-parallel ray is
// non-zero; rays along x, y and z vote and the majority wins, which tolerates the small holes of scanned
// meshes (the bunny's base) and the overlapping shells of multi-part models (the truck's wheels).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "fg/assets/mesh.hpp"

namespace fg::assets {

struct VoxelGrid {
  Eigen::Vector3d origin;   // corner of voxel (0,0,0), m
  double size = 0.0;        // voxel edge, m
  Eigen::Vector3i dims{0, 0, 0};
  std::vector<unsigned char> solid;  // dims.x * dims.y * dims.z, x fastest

  int index(int x, int y, int z) const { return x + dims.x() * (y + dims.y() * z); }
  Eigen::Vector3d centre(int x, int y, int z) const {
    return origin + size * Eigen::Vector3d(x + 0.5, y + 0.5, z + 0.5);
  }
  int count() const;
  double volume() const { return count() * size * size * size; }
};

// `cells_on_longest` voxels along the bounding box's longest side.
VoxelGrid voxelize(const Mesh& mesh, int cells_on_longest);

struct MassProperties {
  double volume = 0.0;                 // m^3
  double mass = 0.0;                   // kg
  Eigen::Vector3d com = Eigen::Vector3d::Zero();  // m
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // kg m^2 about the COM, mesh axes
};

// Uniform-density mass properties from the voxels (each voxel a small cube).
MassProperties mass_properties(const VoxelGrid& grid, double density);

}  // namespace fg::assets
