// The synthetic RealSense D415: renders the object mesh and the hand's primitive geoms (which occlude it) from
// simulator truth into an aligned colour image and a Z16 depth image with a D415-like noise model:
//  - axial noise RMS = Z^2 * subpixel / (f_px * baseline) (REFERENCE: ~0.46 mm at 0.4 m for 640 px, 65 deg),
//  - holes at depth discontinuities (edge), on grazing surfaces, in the stereo shadow of near surfaces, and a
//    small random dropout; no data nearer than the minimum range,
//  - 1 mm quantisation (Z16 in mm), colour with per-channel Gaussian noise and 8-bit quantisation.
// Lighting is a ring light at the camera (ambient + Lambert toward the camera) plus an optional key light fixed in
// the hand frame that the tracker does not model.
#pragma once

#include "fg/tracker_sim/camera.hpp"
#include "fg/tracker_sim/mesh.hpp"
#include "fg/tracker_sim/rasterizer.hpp"

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace fg::tracker_sim {

// MuJoCo mjtGeom codes used in sim_truth_t.geom_type.
enum class GeomType : int { kSphere = 2, kCapsule = 3, kCylinder = 5, kBox = 6 };

struct Occluder {
  GeomType type = GeomType::kCapsule;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // MuJoCo size parameters, m
  Eigen::Isometry3d pose_H = Eigen::Isometry3d::Identity();
  Eigen::Vector3f colour{0.15F, 0.15F, 0.17F};  // RGB albedo 0..1
};

// What the simulator knows and the camera needs: the object's pose and the occluding hand geoms.
struct SceneTruth {
  Eigen::Isometry3d object_pose_H = Eigen::Isometry3d::Identity();
  std::vector<Occluder> occluders;
};

struct D415Config {
  int width = 640;             // px
  int height = 480;            // px
  double hfov_deg = 65.0;      // deg
  double baseline_m = 0.055;   // m
  double subpixel = 0.08;      // stereo matcher subpixel RMS, px
  double min_range_m = 0.28;   // m (nearer: no data)
  double max_range_m = 3.0;    // m
  double edge_jump_m = 0.008;  // neighbour depth step that counts as an edge, m
  double edge_hole_probability = 0.5;
  double grazing_deg = 78.0;  // angle between surface normal and view ray beyond which depth drops out, deg
  double random_hole_probability = 0.003;
  bool stereo_shadow = true;         // holes where the right imager cannot see (occlusion by nearer surfaces)
  double colour_noise = 2.0;         // per-channel Gaussian noise, 8-bit levels RMS
  double ambient = 0.45;             // ring-light model: albedo * (ambient + diffuse * cos)
  double diffuse = 0.55;
  double key_light = 0.12;           // extra Lambert light fixed in H (not modelled by the tracker)
  Eigen::Vector3d key_light_dir_H{0.3, -0.4, -0.866};  // direction the key light shines toward
  double background_depth_m = 1.4;   // fronto-parallel far surface (the room), m
  Eigen::Vector3f background_colour{0.45F, 0.47F, 0.50F};
};

struct RgbdFrame {
  int64_t seq = 0;
  int64_t capture_utime = 0;  // microseconds
  cv::Rect roi;               // pixels that were read out; outside it colour = 0 and depth = 0
  cv::Mat3b colour;           // BGR, full resolution
  cv::Mat_<uint16_t> depth_mm;  // Z16, mm, 0 = no data, full resolution
};

// Counts of what each capture produced (for tests and the noise report).
struct CaptureStats {
  int pixels = 0;
  int object_pixels = 0;
  int occluder_pixels = 0;
  int holes = 0;
};

class SyntheticD415 {
 public:
  SyntheticD415(ObjectMesh mesh, const D415Config& config, const Eigen::Isometry3d& T_H_C, uint64_t seed);

  [[nodiscard]] const PinholeCamera& intrinsics() const { return cam_; }
  [[nodiscard]] const Eigen::Isometry3d& T_H_C() const { return T_H_C_; }
  [[nodiscard]] const D415Config& config() const { return cfg_; }
  [[nodiscard]] const ObjectMesh& mesh() const { return mesh_; }

  // Renders the region roi (clipped to the image; use intrinsics().full() for a whole frame) into `out`.
  // Throws std::invalid_argument on a non-finite or non-rigid pose. The caller checks visibility separately
  // (object_in_view) to reject a pose off camera.
  CaptureStats capture(const SceneTruth& truth, const cv::Rect& roi, RgbdFrame& out);

  // True when the object's bounding sphere projects at least partly into the image in front of the camera.
  [[nodiscard]] bool object_in_view(const Eigen::Isometry3d& object_pose_H) const;

  // Noise-free depth (m, kEmptyDepth = nothing) of the last capture, for renderer tests.
  [[nodiscard]] const ZBuffer& zbuffer() const { return zbuf_; }

  // Axial depth noise RMS at depth z, m.
  [[nodiscard]] double axial_sigma(double z_m) const;

 private:
  void tessellate(const Occluder& o, const Eigen::Isometry3f& T_C_G);
  // xorshift64*: per-pixel random numbers must cost a few ns (inlined here for that reason).
  uint64_t next_random() {
    rng_ ^= rng_ >> 12;
    rng_ ^= rng_ << 25;
    rng_ ^= rng_ >> 27;
    return rng_ * 0x2545F4914F6CDD1DULL;
  }
  float uniform() { return static_cast<float>(next_random() >> 40) * (1.0F / 16777216.0F); }
  float gaussian() { return normal_table_[static_cast<size_t>(next_random() >> 48)]; }

  ObjectMesh mesh_;
  D415Config cfg_;
  PinholeCamera cam_;
  Eigen::Isometry3d T_H_C_;
  Eigen::Isometry3d T_C_H_;
  uint64_t rng_;
  std::vector<float> normal_table_;
  ZBuffer zbuf_;
  cv::Rect last_roi_;
  std::vector<Eigen::Vector3f> object_C_;
  std::vector<Eigen::Vector3f> object_normals_C_;
  struct OccluderMesh {
    std::vector<Eigen::Vector3f> vertices_C;
    std::vector<Eigen::Vector3i> triangles;
    std::vector<Eigen::Vector3f> normals_C;  // per triangle
    Eigen::Vector3f colour;
  };
  std::vector<OccluderMesh> occluder_meshes_;
  size_t occluder_count_ = 0;
  cv::Mat1f normal_dot_;  // |n . view| per ROI pixel of the last capture
};

// Colour visualisation of a Z16 depth image (near = warm, far = cool, no data = black) over [near_m, far_m].
cv::Mat3b depth_visualisation(const cv::Mat_<uint16_t>& depth_mm, double near_m, double far_m);

// Writes colour and depth-visualisation PNGs side by side into path. Throws std::runtime_error on failure.
void write_frame_png(const std::string& path, const RgbdFrame& frame, double near_m, double far_m);

}  // namespace fg::tracker_sim
