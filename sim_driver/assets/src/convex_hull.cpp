#include "fg/assets/convex_hull.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include <Eigen/Dense>

namespace fg::assets {

namespace {

struct Face {
  int a, b, c;
  Eigen::Vector3d n;  // unit outward normal
  double d;           // n . x = d on the plane
  bool alive;
};

Face make_face(const std::vector<Eigen::Vector3d>& p, int a, int b, int c) {
  Face f{a, b, c, Eigen::Vector3d::Zero(), 0.0, true};
  Eigen::Vector3d n = (p[b] - p[a]).cross(p[c] - p[a]);
  const double len = n.norm();
  f.n = len > 0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::Zero();
  f.d = f.n.dot(p[a]);
  return f;
}

}  // namespace

ConvexHull convex_hull(const std::vector<Eigen::Vector3d>& pts, double eps) {
  ConvexHull out;
  const int n = static_cast<int>(pts.size());
  if (n < 4) return out;
  // Scale-aware tolerance.
  Eigen::Vector3d lo = pts[0], hi = pts[0];
  for (const auto& p : pts) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double scale = (hi - lo).norm();
  if (scale <= 0) return out;
  const double tol = eps * scale + 1e-12;

  // Initial tetrahedron: two extreme points, the farthest from their line, the farthest from that plane.
  int i0 = 0, i1 = 0;
  for (int i = 0; i < n; ++i) {
    if (pts[i].x() < pts[i0].x()) i0 = i;
    if (pts[i].x() > pts[i1].x()) i1 = i;
  }
  if (i0 == i1) {
    double best = -1;
    for (int i = 0; i < n; ++i) {
      const double dd = (pts[i] - pts[i0]).squaredNorm();
      if (dd > best) best = dd, i1 = i;
    }
  }
  int i2 = -1;
  double best = tol;
  const Eigen::Vector3d dir = (pts[i1] - pts[i0]).normalized();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d r = pts[i] - pts[i0];
    const double dd = (r - dir * dir.dot(r)).norm();
    if (dd > best) best = dd, i2 = i;
  }
  if (i2 < 0) return out;
  const Eigen::Vector3d pn = (pts[i1] - pts[i0]).cross(pts[i2] - pts[i0]).normalized();
  int i3 = -1;
  best = tol;
  for (int i = 0; i < n; ++i) {
    const double dd = std::abs(pn.dot(pts[i] - pts[i0]));
    if (dd > best) best = dd, i3 = i;
  }
  if (i3 < 0) return out;

  std::vector<Face> faces;
  if (pn.dot(pts[i3] - pts[i0]) > 0) std::swap(i1, i2);  // make (i0,i1,i2) face away from i3
  faces.push_back(make_face(pts, i0, i1, i2));
  faces.push_back(make_face(pts, i0, i3, i1));
  faces.push_back(make_face(pts, i1, i3, i2));
  faces.push_back(make_face(pts, i2, i3, i0));

  std::vector<bool> used(n, false);
  used[i0] = used[i1] = used[i2] = used[i3] = true;
  for (int p = 0; p < n; ++p) {
    if (used[p]) continue;
    // Faces this point sees.
    std::vector<int> visible;
    for (int f = 0; f < static_cast<int>(faces.size()); ++f) {
      if (faces[f].alive && faces[f].n.dot(pts[p]) - faces[f].d > tol) visible.push_back(f);
    }
    if (visible.empty()) continue;  // inside
    used[p] = true;
    // Horizon: directed edges of visible faces whose reverse edge is not on a visible face.
    std::map<std::pair<int, int>, int> edge_count;
    for (int f : visible) {
      const int v[3] = {faces[f].a, faces[f].b, faces[f].c};
      for (int k = 0; k < 3; ++k) edge_count[{v[k], v[(k + 1) % 3]}] += 1;
    }
    std::vector<std::pair<int, int>> horizon;
    for (const auto& [e, cnt] : edge_count) {
      if (edge_count.find({e.second, e.first}) == edge_count.end()) horizon.push_back(e);
    }
    for (int f : visible) faces[f].alive = false;
    for (const auto& e : horizon) faces.push_back(make_face(pts, e.first, e.second, p));
    // Compact occasionally.
    if (faces.size() > 4096) {
      std::vector<Face> alive;
      for (const auto& f : faces)
        if (f.alive) alive.push_back(f);
      faces.swap(alive);
    }
  }

  std::map<int, int> remap;
  for (const auto& f : faces) {
    if (!f.alive) continue;
    std::array<int, 3> t{};
    const int v[3] = {f.a, f.b, f.c};
    for (int k = 0; k < 3; ++k) {
      auto it = remap.find(v[k]);
      if (it == remap.end()) {
        it = remap.emplace(v[k], static_cast<int>(out.vertices.size())).first;
        out.vertices.push_back(pts[v[k]]);
      }
      t[k] = it->second;
    }
    out.triangles.push_back(t);
  }
  return out;
}

double ConvexHull::volume() const {
  if (vertices.empty()) return 0.0;
  const Eigen::Vector3d o = vertices[0];
  double v = 0.0;
  for (const auto& t : triangles) {
    v += (vertices[t[0]] - o).dot((vertices[t[1]] - o).cross(vertices[t[2]] - o)) / 6.0;
  }
  return v;
}

Eigen::Vector3d ConvexHull::centroid() const {
  if (vertices.empty()) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d o = vertices[0];
  double vol = 0.0;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& t : triangles) {
    const Eigen::Vector3d a = vertices[t[0]] - o, b = vertices[t[1]] - o, cc = vertices[t[2]] - o;
    const double v = a.dot(b.cross(cc)) / 6.0;
    vol += v;
    c += v * (a + b + cc) / 4.0;
  }
  return vol > 0 ? Eigen::Vector3d(o + c / vol) : o;
}

bool ConvexHull::contains(const Eigen::Vector3d& p, double tol) const {
  if (triangles.empty()) return false;
  for (const auto& t : triangles) {
    const Eigen::Vector3d n = (vertices[t[1]] - vertices[t[0]]).cross(vertices[t[2]] - vertices[t[0]]);
    const double len = n.norm();
    if (len <= 0) continue;
    if ((n / len).dot(p - vertices[t[0]]) > tol) return false;
  }
  return true;
}

std::vector<Eigen::Vector3d> farthest_point_subset(const std::vector<Eigen::Vector3d>& points, int max_points) {
  const int n = static_cast<int>(points.size());
  if (n <= max_points) return points;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= n;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : points) cov += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  std::vector<int> chosen;
  std::vector<bool> taken(n, false);
  auto take = [&](int i) {
    if (!taken[i]) {
      taken[i] = true;
      chosen.push_back(i);
    }
  };
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::Vector3d a = es.eigenvectors().col(axis);
    int lo = 0, hi = 0;
    for (int i = 0; i < n; ++i) {
      if (a.dot(points[i]) < a.dot(points[lo])) lo = i;
      if (a.dot(points[i]) > a.dot(points[hi])) hi = i;
    }
    take(lo);
    take(hi);
  }
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  for (int c : chosen)
    for (int i = 0; i < n; ++i) dist[i] = std::min(dist[i], (points[i] - points[c]).squaredNorm());
  while (static_cast<int>(chosen.size()) < max_points) {
    int far = -1;
    double best = -1.0;
    for (int i = 0; i < n; ++i)
      if (!taken[i] && dist[i] > best) best = dist[i], far = i;
    if (far < 0) break;
    take(far);
    for (int i = 0; i < n; ++i) dist[i] = std::min(dist[i], (points[i] - points[far]).squaredNorm());
  }
  std::vector<Eigen::Vector3d> out;
  out.reserve(chosen.size());
  for (int c : chosen) out.push_back(points[c]);
  return out;
}

}  // namespace fg::assets
