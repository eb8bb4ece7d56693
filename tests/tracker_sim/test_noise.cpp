// Noise model statistics: axial noise growing with Z^2, 1 mm quantisation, holes at edges, grazing surfaces
// and below the minimum range, colour noise.
#include "fg/tracker_sim/mesh.hpp"
#include "fg/tracker_sim/synthetic_camera.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace fg::tracker_sim {
namespace {

Eigen::Isometry3d camera_looking_down_minus_z_H() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  return T;
}

// A large flat box face (the wall) at distance z in front of the camera, measured over the central pixels.
struct PlaneStats {
  double mean_err_mm = 0;
  double std_mm = 0;
  int holes = 0;
  int n = 0;
};

PlaneStats measure_plane(double z, const D415Config& cfg, uint64_t seed) {
  SyntheticD415 dut(make_lettered_cube(0.01), cfg, camera_looking_down_minus_z_H(), seed);
  SceneTruth truth;
  truth.object_pose_H.translation() = Eigen::Vector3d(0.3, 0.3, -0.5);  // out of view
  Occluder wall;
  wall.type = GeomType::kBox;
  wall.size = Eigen::Vector3d(0.3, 0.3, 0.01);
  wall.pose_H.translation() = Eigen::Vector3d(0, 0, -(z + 0.01));
  truth.occluders.push_back(wall);
  RgbdFrame frame;
  const cv::Rect roi(220, 140, 200, 200);
  dut.capture(truth, roi, frame);
  PlaneStats s;
  double sum = 0, sum2 = 0;
  for (int y = roi.y; y < roi.y + roi.height; ++y) {
    for (int x = roi.x; x < roi.x + roi.width; ++x) {
      const uint16_t d = frame.depth_mm(y, x);
      if (d == 0) {
        ++s.holes;
        continue;
      }
      const double e = d - z * 1000.0;
      sum += e;
      sum2 += e * e;
      ++s.n;
    }
  }
  s.mean_err_mm = sum / s.n;
  s.std_mm = std::sqrt(sum2 / s.n - s.mean_err_mm * s.mean_err_mm);
  return s;
}

TEST(Noise, AxialNoiseFollowsTheStereoModel) {
  D415Config cfg;
  cfg.edge_hole_probability = 0;
  cfg.random_hole_probability = 0;
  SyntheticD415 ref(make_lettered_cube(0.01), cfg, camera_looking_down_minus_z_H(), 1);
  for (double z : {0.40, 0.60, 0.80}) {
    const PlaneStats s = measure_plane(z, cfg, 7);
    const double sigma_mm = 1000.0 * ref.axial_sigma(z);
    // Quantising to 1 mm adds a uniform error of variance 1/12 mm^2.
    const double expect = std::sqrt(sigma_mm * sigma_mm + 1.0 / 12.0);
    EXPECT_NEAR(s.std_mm, expect, 0.08 * expect) << "z=" << z;
    EXPECT_NEAR(s.mean_err_mm, 0.0, 0.05) << "z=" << z;
    EXPECT_EQ(s.holes, 0);
  }
  // The model itself: sigma = Z^2 * subpixel / (f * baseline), about 0.46 mm at 0.4 m for 640 px and 65 deg.
  EXPECT_NEAR(1000.0 * ref.axial_sigma(0.4), 0.46, 0.02);
  EXPECT_NEAR(ref.axial_sigma(0.8) / ref.axial_sigma(0.4), 4.0, 1e-9);
}

TEST(Noise, DepthIsQuantisedToMillimetres) {
  D415Config cfg;
  cfg.subpixel = 0;  // no noise: every reading equals the rounded true depth
  cfg.edge_hole_probability = 0;
  cfg.random_hole_probability = 0;
  const PlaneStats s = measure_plane(0.4004, cfg, 1);
  EXPECT_NEAR(s.mean_err_mm, -0.4, 1e-6);  // 400.4 mm reads as 400
  EXPECT_NEAR(s.std_mm, 0.0, 1e-5);
}

TEST(Noise, HolesAtEdgesGrazingAndBelowMinimumRange) {
  D415Config cfg;
  cfg.random_hole_probability = 0;
  cfg.stereo_shadow = false;
  SyntheticD415 dut(make_lettered_cube(0.05), cfg, camera_looking_down_minus_z_H(), 3);
  SceneTruth truth;
  truth.object_pose_H.translation() = Eigen::Vector3d(0, 0, -0.40);
  RgbdFrame frame;
  dut.capture(truth, dut.intrinsics().full(), frame);
  const int cx = static_cast<int>(dut.intrinsics().cx);
  const int cy = static_cast<int>(dut.intrinsics().cy);
  const int edge = static_cast<int>(dut.intrinsics().fx * 0.025 / 0.375);
  // Along the cube's silhouette about half the pixels are holes; inside the face none.
  int edge_holes = 0;
  int edge_px = 0;
  for (int dy = -edge + 3; dy < edge - 3; ++dy) {
    for (int side : {-1, 1}) {
      for (int k = -1; k <= 0; ++k) {
        const int x = cx + side * (edge + k);
        ++edge_px;
        edge_holes += frame.depth_mm(cy + dy, x) == 0 ? 1 : 0;
      }
    }
  }
  EXPECT_GT(edge_holes, edge_px / 8);
  int inner_holes = 0;
  for (int dy = -edge + 4; dy < edge - 4; ++dy)
    for (int dx = -edge + 4; dx < edge - 4; ++dx) inner_holes += frame.depth_mm(cy + dy, cx + dx) == 0 ? 1 : 0;
  EXPECT_EQ(inner_holes, 0);

  // A face seen at 85 deg (beyond the 78 deg grazing limit) returns nothing.
  SceneTruth grazing;
  grazing.object_pose_H.translation() = Eigen::Vector3d(0.3, 0.3, -0.5);
  Occluder plate;
  plate.type = GeomType::kBox;
  plate.size = Eigen::Vector3d(0.1, 0.1, 0.0001);  // thin: its rim covers no whole pixel
  plate.pose_H.linear() = Eigen::AngleAxisd(85.0 * M_PI / 180.0, Eigen::Vector3d::UnitX()).toRotationMatrix();
  plate.pose_H.translation() = Eigen::Vector3d(0, 0, -0.45);
  grazing.occluders.push_back(plate);
  const CaptureStats st = dut.capture(grazing, cv::Rect(cx - 20, cy - 60, 40, 120), frame);
  int plate_valid = 0;
  for (int y = cy - 60; y < cy + 60; ++y)
    for (int x = cx - 20; x < cx + 20; ++x) {
      const uint16_t d = frame.depth_mm(y, x);
      plate_valid += (d != 0 && d < 1000) ? 1 : 0;
    }
  EXPECT_GT(st.occluder_pixels, 200);
  EXPECT_LT(plate_valid, st.occluder_pixels / 10);

  // Nearer than the minimum range: no data.
  SceneTruth near;
  near.object_pose_H.translation() = Eigen::Vector3d(0, 0, -0.20);
  dut.capture(near, cv::Rect(cx - 10, cy - 10, 20, 20), frame);
  for (int y = cy - 10; y < cy + 10; ++y)
    for (int x = cx - 10; x < cx + 10; ++x) ASSERT_EQ(frame.depth_mm(y, x), 0);
}

TEST(Noise, StereoShadowBesideNearObjects) {
  D415Config cfg;
  cfg.edge_hole_probability = 0;
  cfg.random_hole_probability = 0;
  SyntheticD415 dut(make_lettered_cube(0.05), cfg, camera_looking_down_minus_z_H(), 3);
  SceneTruth truth;
  truth.object_pose_H.translation() = Eigen::Vector3d(0, 0, -0.40);
  RgbdFrame frame;
  dut.capture(truth, dut.intrinsics().full(), frame);
  // Background at 1.4 m behind a face at 0.375 m: shadow width f*B*(1/0.375 - 1/1.4) px on one side only.
  const auto& cam = dut.intrinsics();
  const double width = cam.fx * 0.055 * (1 / 0.375 - 1 / 1.4);
  const int cy = static_cast<int>(cam.cy);
  const int edge = static_cast<int>(cam.fx * 0.025 / 0.375);
  int left = 0;
  int right = 0;
  for (int x = 0; x < cam.width; ++x) {
    if (frame.depth_mm(cy, x) != 0) continue;
    (x < cam.cx ? left : right)++;
  }
  EXPECT_NEAR(left, width, 3.0);
  EXPECT_EQ(right, 0);
  EXPECT_NEAR(frame.depth_mm(cy, static_cast<int>(cam.cx) - edge - static_cast<int>(width) - 3), 1400, 30);
}

TEST(Noise, ColourNoiseHasTheConfiguredSpread) {
  D415Config cfg;
  cfg.colour_noise = 3.0;
  SyntheticD415 dut(make_lettered_cube(0.01), cfg, camera_looking_down_minus_z_H(), 5);
  SceneTruth truth;
  truth.object_pose_H.translation() = Eigen::Vector3d(0.3, 0.3, -0.5);  // out of view: only background
  RgbdFrame frame;
  const cv::Rect roi(200, 150, 200, 150);
  dut.capture(truth, roi, frame);
  cv::Scalar mean, stddev;
  cv::meanStdDev(frame.colour(roi), mean, stddev);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(stddev[c], 3.0, 0.3) << "channel " << c;
}

}  // namespace
}  // namespace fg::tracker_sim
