#include "fg/assets/voxels.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace fg::assets {

int VoxelGrid::count() const {
  int n = 0;
  for (unsigned char s : solid) n += s ? 1 : 0;
  return n;
}

namespace {

// For rays along `axis` through every column of the grid, accumulates the winding number per voxel and
// writes 1 where it is non-zero into votes (added).
void vote_along(const Mesh& mesh, const VoxelGrid& g, int axis, std::vector<unsigned char>* votes) {
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  const int nu = g.dims[u], nv = g.dims[v], na = g.dims[axis];
  // Crossings per column: (coordinate along axis, +1/-1).
  std::vector<std::vector<std::pair<double, int>>> cols(static_cast<size_t>(nu) * nv);
  // A tiny irrational offset keeps rays off edges and vertices of axis-aligned meshes.
  const double jitter_u = 1.2345e-4 * g.size, jitter_v = 0.8765e-4 * g.size;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const Eigen::Vector3d& b = mesh.vertices[t[1]];
    const Eigen::Vector3d& c = mesh.vertices[t[2]];
    const double umin = std::min({a[u], b[u], c[u]}), umax = std::max({a[u], b[u], c[u]});
    const double vmin = std::min({a[v], b[v], c[v]}), vmax = std::max({a[v], b[v], c[v]});
    const int iu0 = std::max(0, static_cast<int>(std::floor((umin - g.origin[u]) / g.size - 0.5)));
    const int iu1 = std::min(nu - 1, static_cast<int>(std::ceil((umax - g.origin[u]) / g.size - 0.5)));
    const int iv0 = std::max(0, static_cast<int>(std::floor((vmin - g.origin[v]) / g.size - 0.5)));
    const int iv1 = std::min(nv - 1, static_cast<int>(std::ceil((vmax - g.origin[v]) / g.size - 0.5)));
    // Orientation of the triangle's projection decides the crossing's sign.
    const double area = (b[u] - a[u]) * (c[v] - a[v]) - (c[u] - a[u]) * (b[v] - a[v]);
    if (area == 0.0) continue;
    const int sign = area > 0 ? 1 : -1;
    for (int iu = iu0; iu <= iu1; ++iu) {
      const double pu = g.origin[u] + (iu + 0.5) * g.size + jitter_u;
      for (int iv = iv0; iv <= iv1; ++iv) {
        const double pv = g.origin[v] + (iv + 0.5) * g.size + jitter_v;
        // Barycentric coordinates of (pu, pv) in the projected triangle.
        const double w0 = ((b[u] - pu) * (c[v] - pv) - (c[u] - pu) * (b[v] - pv)) / area;
        const double w1 = ((c[u] - pu) * (a[v] - pv) - (a[u] - pu) * (c[v] - pv)) / area;
        const double w2 = 1.0 - w0 - w1;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        const double pa = w0 * a[axis] + w1 * b[axis] + w2 * c[axis];
        cols[static_cast<size_t>(iu) * nv + iv].emplace_back(pa, sign);
      }
    }
  }
  for (int iu = 0; iu < nu; ++iu) {
    for (int iv = 0; iv < nv; ++iv) {
      auto& col = cols[static_cast<size_t>(iu) * nv + iv];
      if (col.empty()) continue;
      std::sort(col.begin(), col.end());
      size_t k = 0;
      int winding = 0;
      for (int ia = 0; ia < na; ++ia) {
        const double pa = g.origin[axis] + (ia + 0.5) * g.size;
        while (k < col.size() && col[k].first < pa) winding += col[k++].second;
        if (winding != 0) {
          int idx[3];
          idx[axis] = ia;
          idx[u] = iu;
          idx[v] = iv;
          (*votes)[g.index(idx[0], idx[1], idx[2])] += 1;
        }
      }
    }
  }
}

}  // namespace

VoxelGrid voxelize(const Mesh& mesh, int cells_on_longest) {
  VoxelGrid g;
  const Eigen::Vector3d lo = mesh.bbox_min(), hi = mesh.bbox_max();
  const Eigen::Vector3d ext = hi - lo;
  g.size = ext.maxCoeff() / cells_on_longest;
  for (int k = 0; k < 3; ++k) g.dims[k] = std::max(1, static_cast<int>(std::ceil(ext[k] / g.size)) + 2);
  g.origin = lo - Eigen::Vector3d::Constant(g.size);
  std::vector<unsigned char> votes(static_cast<size_t>(g.dims.prod()), 0);
  for (int axis = 0; axis < 3; ++axis) vote_along(mesh, g, axis, &votes);
  g.solid.assign(votes.size(), 0);
  for (size_t i = 0; i < votes.size(); ++i) g.solid[i] = votes[i] >= 2 ? 1 : 0;
  return g;
}

MassProperties mass_properties(const VoxelGrid& g, double density) {
  MassProperties mp;
  const double cell = g.size * g.size * g.size;
  const double m_cell = cell * density;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0;
  for (int z = 0; z < g.dims.z(); ++z)
    for (int y = 0; y < g.dims.y(); ++y)
      for (int x = 0; x < g.dims.x(); ++x)
        if (g.solid[g.index(x, y, z)]) {
          sum += g.centre(x, y, z);
          ++n;
        }
  if (n == 0) return mp;
  mp.volume = n * cell;
  mp.mass = mp.volume * density;
  mp.com = sum / n;
  Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
  for (int z = 0; z < g.dims.z(); ++z)
    for (int y = 0; y < g.dims.y(); ++y)
      for (int x = 0; x < g.dims.x(); ++x)
        if (g.solid[g.index(x, y, z)]) {
          const Eigen::Vector3d r = g.centre(x, y, z) - mp.com;
          I += m_cell * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
        }
  // Each voxel's own inertia (a cube of edge s: m s^2 / 6 about each axis).
  I += Eigen::Matrix3d::Identity() * (mp.mass * g.size * g.size / 6.0);
  mp.inertia = I;
  return mp;
}

}  // namespace fg::assets
