// Approximate convex decomposition for collision: MuJoCo collides with the convex hull of each mesh geom,
// so a non-convex object (bunny ears, duck head, truck cab) is split into pieces that are each nearly
// convex and together follow the concavities. Debian has no V-HACD, so this is a simple, documented one:
//
//   1. Voxelise the solid (voxels.hpp).
//   2. Start with one cluster holding every solid voxel. Its "concavity" is the volume its convex hull
//      adds beyond its voxels, relative to the whole object's volume.
//   3. Repeatedly split the cluster with the largest concavity in two by 2-means on the voxel centres
//      (seeded with the two extremes along its principal axis), until every cluster's concavity is below
//      `max_concavity` or `max_pieces` is reached.
//   4. Each piece's hull is built from its voxel centres plus the mesh vertices nearest to it (so the
//      outer surface is the real one), thinned to `max_hull_vertices` by farthest-point sampling.
//
// The figure of merit (measured, printed by make_assets) is the false volume: the part of the union of
// hulls that lies outside the solid, relative to the solid's volume, compared with a single convex hull.
#pragma once

#include <vector>

#include "fg/assets/convex_hull.hpp"
#include "fg/assets/mesh.hpp"
#include "fg/assets/voxels.hpp"

namespace fg::assets {

struct DecomposeOptions {
  int max_pieces = 12;
  double max_concavity = 0.01;   // hull excess per piece / object volume
  int max_hull_vertices = 48;
  int kmeans_iterations = 20;
};

struct Decomposition {
  std::vector<ConvexHull> pieces;
  double solid_volume = 0.0;          // m^3 (voxels)
  double single_hull_false = 0.0;     // false volume fraction of one convex hull of the object
  double union_false = 0.0;           // false volume fraction of the union of the pieces
  double union_missing = 0.0;         // solid volume fraction not covered by any piece
};

Decomposition decompose(const Mesh& mesh, const VoxelGrid& grid, const DecomposeOptions& options);

// False and missing volume fractions of a set of hulls against the voxel solid.
void measure_cover(const VoxelGrid& grid, const std::vector<ConvexHull>& hulls, double* false_fraction,
                   double* missing_fraction);

}  // namespace fg::assets
