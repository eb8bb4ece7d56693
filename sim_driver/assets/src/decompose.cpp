#include "fg/assets/decompose.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

namespace fg::assets {

namespace {

struct Cluster {
  std::vector<int> voxels;  // indices into the solid-voxel centre list
  ConvexHull hull;
  double concavity = 0.0;
};

ConvexHull hull_of(const std::vector<Eigen::Vector3d>& pts, int max_vertices) {
  ConvexHull h = convex_hull(pts);
  if (static_cast<int>(h.vertices.size()) > max_vertices) {
    h = convex_hull(farthest_point_subset(h.vertices, max_vertices));
  }
  return h;
}

}  // namespace

void measure_cover(const VoxelGrid& g, const std::vector<ConvexHull>& hulls, double* false_fraction,
                   double* missing_fraction) {
  int solid = 0, false_cells = 0, missing = 0;
  for (int z = 0; z < g.dims.z(); ++z)
    for (int y = 0; y < g.dims.y(); ++y)
      for (int x = 0; x < g.dims.x(); ++x) {
        const bool s = g.solid[g.index(x, y, z)] != 0;
        const Eigen::Vector3d c = g.centre(x, y, z);
        bool covered = false;
        for (const auto& h : hulls) {
          if (h.contains(c, 0.0)) {
            covered = true;
            break;
          }
        }
        solid += s;
        if (covered && !s) ++false_cells;
        if (!covered && s) ++missing;
      }
  *false_fraction = solid ? static_cast<double>(false_cells) / solid : 0.0;
  *missing_fraction = solid ? static_cast<double>(missing) / solid : 0.0;
}

Decomposition decompose(const Mesh& mesh, const VoxelGrid& g, const DecomposeOptions& opt) {
  Decomposition out;
  std::vector<Eigen::Vector3d> centres;
  std::vector<int> cell_of_centre;
  for (int z = 0; z < g.dims.z(); ++z)
    for (int y = 0; y < g.dims.y(); ++y)
      for (int x = 0; x < g.dims.x(); ++x)
        if (g.solid[g.index(x, y, z)]) centres.push_back(g.centre(x, y, z));
  const double cell = g.size * g.size * g.size;
  out.solid_volume = centres.size() * cell;
  if (centres.empty()) return out;

  // Nearest solid voxel of each mesh vertex (brute force over a coarse grid lookup).
  std::vector<int> voxel_index(g.solid.size(), -1);
  {
    int k = 0;
    for (int z = 0; z < g.dims.z(); ++z)
      for (int y = 0; y < g.dims.y(); ++y)
        for (int x = 0; x < g.dims.x(); ++x)
          if (g.solid[g.index(x, y, z)]) voxel_index[g.index(x, y, z)] = k++;
  }
  std::vector<int> vertex_voxel(mesh.vertices.size(), -1);
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    const Eigen::Vector3d q = (mesh.vertices[v] - g.origin) / g.size;
    const int cx = static_cast<int>(std::floor(q.x())), cy = static_cast<int>(std::floor(q.y())),
              cz = static_cast<int>(std::floor(q.z()));
    double best = std::numeric_limits<double>::infinity();
    for (int r = 1; r <= 3 && vertex_voxel[v] < 0; ++r) {
      for (int dz = -r; dz <= r; ++dz)
        for (int dy = -r; dy <= r; ++dy)
          for (int dx = -r; dx <= r; ++dx) {
            const int x = cx + dx, y = cy + dy, z = cz + dz;
            if (x < 0 || y < 0 || z < 0 || x >= g.dims.x() || y >= g.dims.y() || z >= g.dims.z()) continue;
            const int k = voxel_index[g.index(x, y, z)];
            if (k < 0) continue;
            const double d = (centres[k] - mesh.vertices[v]).squaredNorm();
            if (d < best) best = d, vertex_voxel[v] = k;
          }
    }
  }

  auto build = [&](Cluster* c) {
    std::vector<bool> member(centres.size(), false);
    std::vector<Eigen::Vector3d> pts;
    for (int k : c->voxels) {
      member[k] = true;
      pts.push_back(centres[k]);
    }
    for (size_t v = 0; v < mesh.vertices.size(); ++v) {
      if (vertex_voxel[v] >= 0 && member[vertex_voxel[v]]) pts.push_back(mesh.vertices[v]);
    }
    c->hull = hull_of(pts, opt.max_hull_vertices);
    const double own = c->voxels.size() * cell;
    c->concavity = std::max(0.0, c->hull.volume() - own) / out.solid_volume;
  };

  std::vector<Cluster> clusters(1);
  clusters[0].voxels.resize(centres.size());
  for (size_t k = 0; k < centres.size(); ++k) clusters[0].voxels[k] = static_cast<int>(k);
  build(&clusters[0]);
  {
    double f = 0, m = 0;
    measure_cover(g, {clusters[0].hull}, &f, &m);
    out.single_hull_false = f;
  }

  while (static_cast<int>(clusters.size()) < opt.max_pieces) {
    int worst = -1;
    double worst_c = opt.max_concavity;
    for (int i = 0; i < static_cast<int>(clusters.size()); ++i) {
      if (clusters[i].voxels.size() >= 16 && clusters[i].concavity > worst_c) worst_c = clusters[i].concavity, worst = i;
    }
    if (worst < 0) break;
    // 2-means, seeded along the principal axis.
    const auto& vox = clusters[worst].voxels;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int k : vox) mean += centres[k];
    mean /= static_cast<double>(vox.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (int k : vox) cov += (centres[k] - mean) * (centres[k] - mean).transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
    const Eigen::Vector3d axis = es.eigenvectors().col(2);
    Eigen::Vector3d c0 = mean, c1 = mean;
    double lo = 1e300, hi = -1e300;
    for (int k : vox) {
      const double t = axis.dot(centres[k] - mean);
      if (t < lo) lo = t, c0 = centres[k];
      if (t > hi) hi = t, c1 = centres[k];
    }
    std::vector<int> label(vox.size(), 0);
    for (int it = 0; it < opt.kmeans_iterations; ++it) {
      Eigen::Vector3d s0 = Eigen::Vector3d::Zero(), s1 = Eigen::Vector3d::Zero();
      int n0 = 0, n1 = 0;
      for (size_t i = 0; i < vox.size(); ++i) {
        const Eigen::Vector3d& p = centres[vox[i]];
        label[i] = (p - c0).squaredNorm() <= (p - c1).squaredNorm() ? 0 : 1;
        if (label[i] == 0) s0 += p, ++n0;
        else s1 += p, ++n1;
      }
      if (n0 == 0 || n1 == 0) break;
      c0 = s0 / n0;
      c1 = s1 / n1;
    }
    Cluster a, b;
    for (size_t i = 0; i < vox.size(); ++i) (label[i] == 0 ? a : b).voxels.push_back(vox[i]);
    if (a.voxels.empty() || b.voxels.empty()) {
      clusters[worst].concavity = 0.0;  // cannot split further
      continue;
    }
    build(&a);
    build(&b);
    clusters[worst] = std::move(a);
    clusters.push_back(std::move(b));
  }
  for (auto& c : clusters) {
    if (!c.hull.triangles.empty()) out.pieces.push_back(c.hull);
  }
  measure_cover(g, out.pieces, &out.union_false, &out.union_missing);
  return out;
}

}  // namespace fg::assets
