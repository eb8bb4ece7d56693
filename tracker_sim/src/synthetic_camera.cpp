// Synthetic D415: z-buffer render of the object and hand geoms, deferred shading, D415-like depth noise.
#include "fg/tracker_sim/synthetic_camera.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace fg::tracker_sim {

namespace {

// Unit primitive templates: vertex = scale (.) dir + sign * half_length * z.
struct Template {
  std::vector<Eigen::Vector3f> dir;
  std::vector<float> sign;
  std::vector<Eigen::Vector3i> tris;
};

void orient_outward(Template& t) {
  for (auto& tri : t.tris) {
    auto at = [&](int i) {
      return Eigen::Vector3f(t.dir[static_cast<size_t>(i)] + t.sign[static_cast<size_t>(i)] * Eigen::Vector3f::UnitZ());
    };
    const Eigen::Vector3f a = at(tri[0]);
    const Eigen::Vector3f n = (at(tri[1]) - a).cross(at(tri[2]) - a);
    if (n.dot(a + at(tri[1]) + at(tri[2])) < 0) std::swap(tri[1], tri[2]);
  }
}

// Rings of a sphere from the north pole down; split_equator duplicates the equator (capsule halves).
Template make_round(int lon, int lat_half, bool split_equator) {
  Template t;
  std::vector<std::vector<int>> rings;
  auto add_ring = [&](double theta, float sign) {
    std::vector<int> ring;
    for (int i = 0; i < lon; ++i) {
      const double phi = 2 * M_PI * i / lon;
      t.dir.emplace_back(static_cast<float>(std::sin(theta) * std::cos(phi)),
                         static_cast<float>(std::sin(theta) * std::sin(phi)), static_cast<float>(std::cos(theta)));
      t.sign.push_back(sign);
      ring.push_back(static_cast<int>(t.dir.size()) - 1);
    }
    rings.push_back(ring);
  };
  t.dir.emplace_back(0, 0, 1);
  t.sign.push_back(split_equator ? 1.0F : 0.0F);
  const int north = 0;
  for (int j = 1; j <= lat_half; ++j) add_ring(M_PI / 2 * j / lat_half, split_equator ? 1.0F : 0.0F);
  for (int j = split_equator ? 0 : 1; j < lat_half; ++j)
    add_ring(M_PI / 2 + M_PI / 2 * j / lat_half, split_equator ? -1.0F : 0.0F);
  t.dir.emplace_back(0, 0, -1);
  t.sign.push_back(split_equator ? -1.0F : 0.0F);
  const int south = static_cast<int>(t.dir.size()) - 1;
  for (int i = 0; i < lon; ++i) t.tris.emplace_back(north, rings.front()[static_cast<size_t>(i)],
                                                    rings.front()[static_cast<size_t>((i + 1) % lon)]);
  for (size_t r = 0; r + 1 < rings.size(); ++r) {
    for (int i = 0; i < lon; ++i) {
      const int a = rings[r][static_cast<size_t>(i)];
      const int b = rings[r][static_cast<size_t>((i + 1) % lon)];
      const int c = rings[r + 1][static_cast<size_t>(i)];
      const int d = rings[r + 1][static_cast<size_t>((i + 1) % lon)];
      t.tris.emplace_back(a, c, b);
      t.tris.emplace_back(b, c, d);
    }
  }
  for (int i = 0; i < lon; ++i) t.tris.emplace_back(south, rings.back()[static_cast<size_t>((i + 1) % lon)],
                                                    rings.back()[static_cast<size_t>(i)]);
  orient_outward(t);
  return t;
}

Template make_cylinder(int lon) {
  Template t;
  for (int cap = 0; cap < 2; ++cap) {
    const float z = cap == 0 ? 1.0F : -1.0F;
    for (int i = 0; i < lon; ++i) {
      const double phi = 2 * M_PI * i / lon;
      t.dir.emplace_back(static_cast<float>(std::cos(phi)), static_cast<float>(std::sin(phi)), z);
      t.sign.push_back(0.0F);
    }
  }
  t.dir.emplace_back(0, 0, 1);
  t.sign.push_back(0);
  t.dir.emplace_back(0, 0, -1);
  t.sign.push_back(0);
  const int top = 2 * lon;
  const int bottom = 2 * lon + 1;
  for (int i = 0; i < lon; ++i) {
    const int j = (i + 1) % lon;
    t.tris.emplace_back(i, lon + i, j);
    t.tris.emplace_back(j, lon + i, lon + j);
    t.tris.emplace_back(top, i, j);
    t.tris.emplace_back(bottom, lon + j, lon + i);
  }
  orient_outward(t);
  return t;
}

Template make_box() {
  Template t;
  for (int i = 0; i < 8; ++i) {
    t.dir.emplace_back((i & 1) ? 1.0F : -1.0F, (i & 2) ? 1.0F : -1.0F, (i & 4) ? 1.0F : -1.0F);
    t.sign.push_back(0);
  }
  const int faces[6][4] = {{0, 1, 3, 2}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    t.tris.emplace_back(f[0], f[1], f[2]);
    t.tris.emplace_back(f[0], f[2], f[3]);
  }
  orient_outward(t);
  return t;
}

const Template& template_for(GeomType type) {
  static const Template sphere = make_round(12, 4, false);
  static const Template capsule = make_round(12, 3, true);
  static const Template cylinder = make_cylinder(16);
  static const Template box = make_box();
  switch (type) {
    case GeomType::kSphere: return sphere;
    case GeomType::kCapsule: return capsule;
    case GeomType::kCylinder: return cylinder;
    case GeomType::kBox: return box;
  }
  return box;
}

bool is_rigid(const Eigen::Isometry3d& T) {
  if (!T.matrix().allFinite()) return false;
  const Eigen::Matrix3d R = T.linear();
  return (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-6 && R.determinant() > 0;
}

}  // namespace

SyntheticD415::SyntheticD415(ObjectMesh mesh, const D415Config& config, const Eigen::Isometry3d& T_H_C, uint64_t seed)
    : mesh_(std::move(mesh)),
      cfg_(config),
      cam_(PinholeCamera::from_hfov(config.width, config.height, config.hfov_deg)),
      T_H_C_(T_H_C),
      T_C_H_(T_H_C.inverse()),
      rng_(seed * 0x9E3779B97F4A7C15ULL + 0x632BE59BD9B4E019ULL) {
  validate_mesh(mesh_);
  if (!is_rigid(T_H_C)) throw std::invalid_argument("synthetic camera: camera pose is not a rigid transform");
  if (!(cfg_.baseline_m > 0 && cfg_.subpixel >= 0 && cfg_.min_range_m >= 0 && cfg_.max_range_m > cfg_.min_range_m))
    throw std::invalid_argument("synthetic camera: bad baseline/subpixel/range");
  // Standard normal samples drawn once; per pixel a random index picks one (a Box-Muller per pixel would cost
  // more than the whole render of the region).
  std::mt19937_64 gen(seed ^ 0xA5A5A5A5ULL);
  std::normal_distribution<float> nd(0.0F, 1.0F);
  normal_table_.resize(1 << 16);
  for (auto& v : normal_table_) v = nd(gen);
  if (rng_ == 0) rng_ = 1;
}

double SyntheticD415::axial_sigma(double z) const {
  return z * z * cfg_.subpixel / (cam_.fx * cfg_.baseline_m);
}

bool SyntheticD415::object_in_view(const Eigen::Isometry3d& object_pose_H) const {
  const Eigen::Vector3d c = T_C_H_ * object_pose_H.translation();
  return !sphere_roi(cam_, c, mesh_.bounding_radius(), 0).empty();
}

void SyntheticD415::tessellate(const Occluder& o, const Eigen::Isometry3f& T_C_G) {
  const Template& t = template_for(o.type);
  Eigen::Vector3f scale = Eigen::Vector3f::Ones();
  float half = 0.0F;
  const Eigen::Vector3f s = o.size.cast<float>();
  switch (o.type) {
    case GeomType::kSphere: scale = Eigen::Vector3f::Constant(s[0]); break;
    case GeomType::kCapsule: scale = Eigen::Vector3f::Constant(s[0]); half = s[1]; break;
    case GeomType::kCylinder: scale = Eigen::Vector3f(s[0], s[0], s[1]); break;
    case GeomType::kBox: scale = s; break;
  }
  if (occluder_meshes_.size() <= occluder_count_) occluder_meshes_.emplace_back();
  OccluderMesh& m = occluder_meshes_[occluder_count_++];
  m.vertices_C.resize(t.dir.size());
  for (size_t i = 0; i < t.dir.size(); ++i)
    m.vertices_C[i] = T_C_G * Eigen::Vector3f(scale.cwiseProduct(t.dir[i]) + t.sign[i] * half * Eigen::Vector3f::UnitZ());
  m.triangles = t.tris;
  m.normals_C.resize(t.tris.size());
  for (size_t i = 0; i < t.tris.size(); ++i) {
    const Eigen::Vector3f& a = m.vertices_C[static_cast<size_t>(t.tris[i][0])];
    m.normals_C[i] = (m.vertices_C[static_cast<size_t>(t.tris[i][1])] - a)
                         .cross(m.vertices_C[static_cast<size_t>(t.tris[i][2])] - a)
                         .normalized();
  }
  m.colour = o.colour;
}

CaptureStats SyntheticD415::capture(const SceneTruth& truth, const cv::Rect& roi_in, RgbdFrame& out) {
  if (!is_rigid(truth.object_pose_H)) throw std::invalid_argument("synthetic camera: object pose is not finite/rigid");
  for (const auto& o : truth.occluders) {
    if (!is_rigid(o.pose_H) || !o.size.allFinite() || o.size.minCoeff() < 0 || o.size.maxCoeff() > 1.0)
      throw std::invalid_argument("synthetic camera: occluder pose or size invalid");
  }
  if (static_cast<int>(truth.occluders.size()) + 1 >= kMaxItems)
    throw std::invalid_argument("synthetic camera: too many occluders");
  const cv::Rect roi = roi_in & cam_.full();
  if (out.colour.rows != cam_.height || out.colour.cols != cam_.width) {
    out.colour.create(cam_.height, cam_.width);
    out.depth_mm.create(cam_.height, cam_.width);
    out.colour.setTo(cv::Scalar::all(0));
    out.depth_mm.setTo(0);
  } else if (out.roi.area() > 0) {
    out.colour(out.roi & cam_.full()).setTo(cv::Scalar::all(0));
    out.depth_mm(out.roi & cam_.full()).setTo(0);
  }
  out.roi = roi;
  CaptureStats stats;
  zbuf_.reset(cam_, roi);
  if (roi.area() <= 0) return stats;

  // Object into the camera frame.
  const Eigen::Isometry3f T_C_O = (T_C_H_ * truth.object_pose_H).cast<float>();
  object_C_.resize(mesh_.vertices.size());
  object_normals_C_.resize(mesh_.vertices.size());
  for (size_t i = 0; i < mesh_.vertices.size(); ++i) {
    object_C_[i] = T_C_O * mesh_.vertices[i];
    object_normals_C_[i] = T_C_O.linear() * mesh_.normals[i];
  }
  zbuf_.draw(object_C_, mesh_.triangles, 0, mesh_.closed);
  occluder_count_ = 0;
  const Eigen::Isometry3f T_C_H = T_C_H_.cast<float>();
  for (const auto& o : truth.occluders) {
    const Eigen::Isometry3f T_C_G = T_C_H * o.pose_H.cast<float>();
    tessellate(o, T_C_G);
    const OccluderMesh& m = occluder_meshes_[occluder_count_ - 1];
    zbuf_.draw(m.vertices_C, m.triangles, static_cast<int>(occluder_count_), true);
  }

  // Deferred shading: per pixel albedo, normal, true depth.
  const Eigen::Vector3f key_C = (T_C_H_.linear() * cfg_.key_light_dir_H.normalized()).cast<float>();
  const auto bg_z = static_cast<float>(cfg_.background_depth_m);
  normal_dot_.create(roi.height, roi.width);
  cv::Mat1f z_true(roi.height, roi.width);
  const auto ambient = static_cast<float>(cfg_.ambient);
  const auto diffuse = static_cast<float>(cfg_.diffuse);
  const auto key = static_cast<float>(cfg_.key_light);
  const auto cnoise = static_cast<float>(cfg_.colour_noise);
  const auto cxf = static_cast<float>(cam_.cx);
  const auto cyf = static_cast<float>(cam_.cy);
  const auto inv_fx = static_cast<float>(1.0 / cam_.fx);
  const auto inv_fy = static_cast<float>(1.0 / cam_.fy);
  for (int y = roi.y; y < roi.y + roi.height; ++y) {
    const float* zrow = zbuf_.depth().ptr<float>(y);
    const int* irow = zbuf_.id().ptr<int>(y);
    cv::Vec3b* crow = out.colour.ptr<cv::Vec3b>(y);
    float* ndrow = normal_dot_.ptr<float>(y - roi.y);
    float* ztrow = z_true.ptr<float>(y - roi.y);
    for (int x = roi.x; x < roi.x + roi.width; ++x) {
      const int id = irow[x];
      Eigen::Vector3f albedo;
      Eigen::Vector3f n;
      float z;
      if (id < 0) {
        albedo = cfg_.background_colour;
        n = Eigen::Vector3f(0, 0, -1);
        z = bg_z;
      } else {
        const int item = id >> kTriangleBits;
        const int tri = id & kTriangleMask;
        z = zrow[x];
        if (item == 0) {
          const Eigen::Vector3i& t = mesh_.triangles[static_cast<size_t>(tri)];
          const cv::Vec2f bw = zbuf_.bary()(y, x);
          const Eigen::Vector3f b(1.0F - bw[0] - bw[1], bw[0], bw[1]);
          albedo = mesh_.albedo(tri, b[0], b[1], b[2]);
          n = (b[0] * object_normals_C_[static_cast<size_t>(t[0])] + b[1] * object_normals_C_[static_cast<size_t>(t[1])] +
               b[2] * object_normals_C_[static_cast<size_t>(t[2])])
                  .normalized();
          ++stats.object_pixels;
        } else {
          const OccluderMesh& m = occluder_meshes_[static_cast<size_t>(item - 1)];
          n = m.normals_C[static_cast<size_t>(tri)];
          albedo = m.colour;
          ++stats.occluder_pixels;
        }
      }
      const float rx = (static_cast<float>(x) - cxf) * inv_fx;
      const float ry = (static_cast<float>(y) - cyf) * inv_fy;
      const Eigen::Vector3f ray = Eigen::Vector3f(rx, ry, 1.0F) * (1.0F / std::sqrt(rx * rx + ry * ry + 1.0F));
      float cosv = n.dot(ray);
      if (cosv > 0) {  // normal facing away (interpolation or thin surface): face it toward the camera
        n = -n;
        cosv = -cosv;
      }
      cosv = -cosv;
      const float shade = ambient + diffuse * cosv + key * std::max(0.0F, -n.dot(key_C));
      ndrow[x - roi.x] = cosv;
      ztrow[x - roi.x] = z;
      for (int c = 0; c < 3; ++c) {
        const float v = 255.0F * albedo[2 - c] * shade + cnoise * gaussian();
        crow[x][c] = static_cast<uchar>(std::clamp(v + 0.5F, 0.0F, 255.0F));
      }
    }
  }

  // Depth: holes, stereo shadow, axial noise, quantisation.
  const float cos_grazing = static_cast<float>(std::cos(cfg_.grazing_deg * M_PI / 180.0));
  const auto jump = static_cast<float>(cfg_.edge_jump_m);
  const auto p_edge = static_cast<float>(cfg_.edge_hole_probability);
  const auto p_rand = static_cast<float>(cfg_.random_hole_probability);
  const float fb = static_cast<float>(cam_.fx * cfg_.baseline_m);
  const float noise_k = static_cast<float>(cfg_.subpixel / (cam_.fx * cfg_.baseline_m));
  const auto zmin = static_cast<float>(cfg_.min_range_m);
  const auto zmax = static_cast<float>(cfg_.max_range_m);
  for (int r = 0; r < roi.height; ++r) {
    const float* zt = z_true.ptr<float>(r);
    const float* up = z_true.ptr<float>(std::max(0, r - 1));
    const float* dn = z_true.ptr<float>(std::min(roi.height - 1, r + 1));
    const float* nd = normal_dot_.ptr<float>(r);
    uint16_t* drow = out.depth_mm.ptr<uint16_t>(r + roi.y) + roi.x;
    float min_xr = std::numeric_limits<float>::infinity();
    for (int c = roi.width - 1; c >= 0; --c) {
      const float z = zt[c];
      ++stats.pixels;
      bool hole = false;
      if (cfg_.stereo_shadow) {
        // Right imager at +baseline along x: a point is hidden from it when a pixel to its right maps left of it.
        const float xr = static_cast<float>(c) - fb / z;
        if (xr > min_xr + 0.5F) hole = true;
        min_xr = std::min(min_xr, xr);
      }
      if (!hole && (z < zmin || z > zmax)) hole = true;
      if (!hole && nd[c] < cos_grazing) hole = true;
      if (!hole) {
        const float l = zt[std::max(0, c - 1)];
        const float rr = zt[std::min(roi.width - 1, c + 1)];
        const bool edge = std::abs(l - z) > jump || std::abs(rr - z) > jump || std::abs(up[c] - z) > jump ||
                          std::abs(dn[c] - z) > jump;
        if (edge && uniform() < p_edge) hole = true;
      }
      if (!hole && uniform() < p_rand) hole = true;
      if (hole) {
        drow[c] = 0;
        ++stats.holes;
        continue;
      }
      const float zn = z + noise_k * z * z * gaussian();
      drow[c] = static_cast<uint16_t>(std::clamp(zn * 1000.0F + 0.5F, 1.0F, 65535.0F));  // round to 1 mm
    }
  }
  return stats;
}

cv::Mat3b depth_visualisation(const cv::Mat_<uint16_t>& depth_mm, double near_m, double far_m) {
  cv::Mat1b scaled(depth_mm.size());
  const double a = 255.0 / ((far_m - near_m) * 1000.0);
  for (int y = 0; y < depth_mm.rows; ++y) {
    for (int x = 0; x < depth_mm.cols; ++x) {
      const uint16_t d = depth_mm(y, x);
      scaled(y, x) = d == 0 ? 0 : static_cast<uchar>(std::clamp(255.0 - (d - near_m * 1000.0) * a, 1.0, 255.0));
    }
  }
  cv::Mat3b colour;
  cv::applyColorMap(scaled, colour, cv::COLORMAP_TURBO);
  colour.setTo(cv::Scalar::all(0), scaled == 0);
  return colour;
}

void write_frame_png(const std::string& path, const RgbdFrame& frame, double near_m, double far_m) {
  if (frame.colour.empty() || frame.depth_mm.empty()) throw std::runtime_error("write_frame_png: empty frame");
  cv::Mat3b both;
  cv::hconcat(frame.colour, depth_visualisation(frame.depth_mm, near_m, far_m), both);
  if (!cv::imwrite(path, both)) throw std::runtime_error("cannot write PNG " + path);
}

}  // namespace fg::tracker_sim
