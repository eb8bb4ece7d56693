// Renderer correctness: depth of known planes and boxes, perspective-correct interpolation, occlusion order.
#include "fg/tracker_sim/camera.hpp"
#include "fg/tracker_sim/mesh.hpp"
#include "fg/tracker_sim/rasterizer.hpp"
#include "fg/tracker_sim/synthetic_camera.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace fg::tracker_sim {
namespace {

PinholeCamera test_camera() { return PinholeCamera::from_hfov(640, 480, 65.0); }

// A quad in the camera frame given by its four corners.
void draw_quad(ZBuffer& zb, const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c,
               const Eigen::Vector3f& d, int item) {
  const std::vector<Eigen::Vector3f> v = {a, b, c, d};
  const std::vector<Eigen::Vector3i> t = {{0, 1, 2}, {0, 2, 3}};
  zb.draw(v, t, item, false);
}

TEST(Renderer, FrontoParallelPlaneHasExactDepth) {
  const PinholeCamera cam = test_camera();
  ZBuffer dut;
  dut.reset(cam, cam.full());
  draw_quad(dut, {-0.1F, -0.1F, 0.5F}, {0.1F, -0.1F, 0.5F}, {0.1F, 0.1F, 0.5F}, {-0.1F, 0.1F, 0.5F}, 0);
  // The quad spans +-0.1 m at 0.5 m: +-fx*0.2 px around the principal point.
  const double half_px = cam.fx * 0.1 / 0.5;
  int inside = 0;
  for (int y = 0; y < cam.height; ++y) {
    for (int x = 0; x < cam.width; ++x) {
      const double du = std::abs(x - cam.cx);
      const double dv = std::abs(y - cam.cy);
      if (du < half_px - 1 && dv < half_px - 1) {
        ASSERT_NEAR(dut.depth()(y, x), 0.5F, 1e-6F) << x << "," << y;
        ASSERT_GE(dut.id()(y, x), 0);
        ++inside;
      } else if (du > half_px + 1 || dv > half_px + 1) {
        ASSERT_EQ(dut.depth()(y, x), kEmptyDepth) << x << "," << y;
        ASSERT_EQ(dut.id()(y, x), -1);
      }
    }
  }
  EXPECT_GT(inside, 30000);
}

TEST(Renderer, TiltedPlaneIsPerspectiveCorrect) {
  // Plane z = 0.5 + 0.5 x (45 deg about y). Along each pixel ray the exact depth is 0.5 / (1 - 0.5 x/z).
  const PinholeCamera cam = test_camera();
  ZBuffer dut;
  dut.reset(cam, cam.full());
  auto on_plane = [](float x, float y) { return Eigen::Vector3f(x, y, 0.5F + 0.5F * x); };
  draw_quad(dut, on_plane(-0.15F, -0.1F), on_plane(0.15F, -0.1F), on_plane(0.15F, 0.1F), on_plane(-0.15F, 0.1F), 0);
  int checked = 0;
  for (int y = 100; y < 380; y += 7) {
    for (int x = 100; x < 540; x += 7) {
      if (dut.id()(y, x) < 0) continue;
      const double rx = (x - cam.cx) / cam.fx;
      const double z = 0.5 / (1.0 - 0.5 * rx);
      ASSERT_NEAR(dut.depth()(y, x), z, 2e-6) << x << "," << y;
      ++checked;
    }
  }
  EXPECT_GT(checked, 1000);
}

TEST(Renderer, NearerSurfaceWinsAndIdsTellThemApart) {
  const PinholeCamera cam = test_camera();
  ZBuffer dut;
  dut.reset(cam, cam.full());
  draw_quad(dut, {-0.1F, -0.1F, 0.6F}, {0.1F, -0.1F, 0.6F}, {0.1F, 0.1F, 0.6F}, {-0.1F, 0.1F, 0.6F}, 1);
  draw_quad(dut, {-0.02F, -0.02F, 0.4F}, {0.02F, -0.02F, 0.4F}, {0.02F, 0.02F, 0.4F}, {-0.02F, 0.02F, 0.4F}, 2);
  const int cx = static_cast<int>(cam.cx);
  const int cy = static_cast<int>(cam.cy);
  EXPECT_NEAR(dut.depth()(cy, cx), 0.4F, 1e-6F);
  EXPECT_EQ(dut.id()(cy, cx) >> kTriangleBits, 2);
  EXPECT_NEAR(dut.depth()(cy, cx + 60), 0.6F, 1e-6F);
  EXPECT_EQ(dut.id()(cy, cx + 60) >> kTriangleBits, 1);
  // Drawing the far one again after the near one changes nothing.
  draw_quad(dut, {-0.1F, -0.1F, 0.6F}, {0.1F, -0.1F, 0.6F}, {0.1F, 0.1F, 0.6F}, {-0.1F, 0.1F, 0.6F}, 3);
  EXPECT_EQ(dut.id()(cy, cx) >> kTriangleBits, 2);
}

TEST(Renderer, RoiLimitsDrawingAndResetClearsOnlyIt) {
  const PinholeCamera cam = test_camera();
  ZBuffer dut;
  const cv::Rect roi(300, 200, 40, 30);
  dut.reset(cam, roi);
  draw_quad(dut, {-0.2F, -0.2F, 0.5F}, {0.2F, -0.2F, 0.5F}, {0.2F, 0.2F, 0.5F}, {-0.2F, 0.2F, 0.5F}, 0);
  int drawn = 0;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) drawn += dut.id()(y, x) >= 0 ? 1 : 0;
  EXPECT_EQ(drawn, roi.area());
  dut.reset(cam, cv::Rect(0, 0, 10, 10));
  for (int y = roi.y; y < roi.y + roi.height; ++y)
    for (int x = roi.x; x < roi.x + roi.width; ++x) ASSERT_EQ(dut.id()(y, x), -1);
}

TEST(Renderer, BarycentricRecoversThePointOnTheTriangle) {
  const PinholeCamera cam = test_camera();
  const Eigen::Vector3f a(-0.05F, -0.03F, 0.45F), b(0.06F, -0.02F, 0.5F), c(0.0F, 0.05F, 0.4F);
  const Eigen::Vector3f w(0.2F, 0.5F, 0.3F);
  const Eigen::Vector3f p = w[0] * a + w[1] * b + w[2] * c;
  const float u = static_cast<float>(cam.fx * p.x() / p.z() + cam.cx);
  const float v = static_cast<float>(cam.fy * p.y() / p.z() + cam.cy);
  const Eigen::Vector3f dut = pixel_barycentric(cam, u, v, a, b, c);
  EXPECT_NEAR(dut[0], w[0], 1e-4F);
  EXPECT_NEAR(dut[1], w[1], 1e-4F);
  EXPECT_NEAR(dut[2], w[2], 1e-4F);
}

// A noise-free camera looking straight at a cube face.
D415Config noiseless() {
  D415Config c;
  c.subpixel = 0.0;
  c.edge_hole_probability = 0.0;
  c.random_hole_probability = 0.0;
  c.stereo_shadow = false;
  c.colour_noise = 0.0;
  return c;
}

Eigen::Isometry3d camera_looking_down_minus_z_H() {
  // Camera in H at the origin, optical axis along H's -z (like the hand looking down at the object).
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  return T;
}

TEST(SyntheticCamera, CubeFaceDepthIsKnown) {
  // A 50 mm cube with its centre 0.40 m in front of the camera: the facing side is at 0.375 m.
  SyntheticD415 dut(make_lettered_cube(0.05), noiseless(), camera_looking_down_minus_z_H(), 1);
  SceneTruth truth;
  truth.object_pose_H.translation() = Eigen::Vector3d(0, 0, -0.40);
  RgbdFrame frame;
  const CaptureStats st = dut.capture(truth, dut.intrinsics().full(), frame);
  const int cx = static_cast<int>(dut.intrinsics().cx);
  const int cy = static_cast<int>(dut.intrinsics().cy);
  EXPECT_EQ(frame.depth_mm(cy, cx), 375);
  // The face spans +-25 mm at 0.375 m.
  const double half_px = dut.intrinsics().fx * 0.025 / 0.375;
  const int n = static_cast<int>(half_px) - 2;
  for (int dy = -n; dy <= n; dy += 3)
    for (int dx = -n; dx <= n; dx += 3) ASSERT_EQ(frame.depth_mm(cy + dy, cx + dx), 375) << dx << "," << dy;
  // Object pixel count close to the face's projected area.
  EXPECT_NEAR(st.object_pixels, (2 * half_px) * (2 * half_px), 4 * 2 * half_px + 8);
  // Background beyond: the far plane.
  EXPECT_EQ(frame.depth_mm(cy, cx + static_cast<int>(half_px) + 20), 1400);
}

TEST(SyntheticCamera, FingerOccludesObject) {
  SyntheticD415 dut(make_lettered_cube(0.05), noiseless(), camera_looking_down_minus_z_H(), 1);
  SceneTruth truth;
  truth.object_pose_H.translation() = Eigen::Vector3d(0, 0, -0.40);
  Occluder finger;
  finger.type = GeomType::kCapsule;
  finger.size = Eigen::Vector3d(0.01, 0.05, 0);
  finger.pose_H.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  finger.pose_H.translation() = Eigen::Vector3d(0, 0, -0.30);  // axis along x, 0.30 m from the camera
  truth.occluders.push_back(finger);
  RgbdFrame frame;
  const CaptureStats st = dut.capture(truth, dut.intrinsics().full(), frame);
  const int cx = static_cast<int>(dut.intrinsics().cx);
  const int cy = static_cast<int>(dut.intrinsics().cy);
  EXPECT_EQ(frame.depth_mm(cy, cx), 290);  // capsule surface nearest the camera: 0.30 - 0.01
  EXPECT_GT(st.occluder_pixels, 1000);
  // Finger colour (dark) in front of the light cube face.
  const cv::Vec3b c = frame.colour(cy, cx);
  EXPECT_LT(c[0] + c[1] + c[2], 200);
}

TEST(SyntheticCamera, PrimitivesHaveTheirSize) {
  // Sphere, box and cylinder of known size at 0.4 m: the nearest depth is centre - extent.
  struct Case {
    GeomType type;
    Eigen::Vector3d size;
    int expect_mm;
  };
  const Case cases[] = {{GeomType::kSphere, {0.02, 0, 0}, 380},
                        {GeomType::kBox, {0.02, 0.03, 0.015}, 385},
                        {GeomType::kCylinder, {0.02, 0.01, 0}, 390}};
  for (const Case& c : cases) {
    SyntheticD415 dut(make_lettered_cube(0.01), noiseless(), camera_looking_down_minus_z_H(), 1);
    SceneTruth truth;
    truth.object_pose_H.translation() = Eigen::Vector3d(0.2, 0.2, -0.40);  // object out of the way
    Occluder o;
    o.type = c.type;
    o.size = c.size;
    o.pose_H.translation() = Eigen::Vector3d(0, 0, -0.40);
    truth.occluders.push_back(o);
    RgbdFrame frame;
    dut.capture(truth, dut.intrinsics().full(), frame);
    const int cx = static_cast<int>(dut.intrinsics().cx);
    const int cy = static_cast<int>(dut.intrinsics().cy);
    // The tessellated sphere's pole vertex is exact; faces between vertices are at most ~1 mm inside.
    EXPECT_NEAR(frame.depth_mm(cy, cx), c.expect_mm, 1) << static_cast<int>(c.type);
  }
}

TEST(SyntheticCamera, LettersAreOnTheirFaces) {
  // Face A (body -z) toward a camera looking along H's -z from above: with identity orientation the camera
  // sees the cube's +z face F; rotated by pi about x it sees A. The two textures differ.
  SyntheticD415 dut(make_lettered_cube(0.05), noiseless(), camera_looking_down_minus_z_H(), 1);
  SceneTruth truth;
  truth.object_pose_H.translation() = Eigen::Vector3d(0, 0, -0.40);
  RgbdFrame f_face;
  dut.capture(truth, dut.intrinsics().full(), f_face);
  const cv::Mat f_img = f_face.colour.clone();
  truth.object_pose_H.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  RgbdFrame a_face;
  dut.capture(truth, dut.intrinsics().full(), a_face);
  const double diff = cv::norm(f_img, a_face.colour, cv::NORM_L1) / (255.0 * 3);
  EXPECT_GT(diff, 500.0);  // many pixels differ: a different letter and tint
}

}  // namespace
}  // namespace fg::tracker_sim
