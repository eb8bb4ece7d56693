// The asset pipeline's geometry: convex hulls, voxel mass properties, the convex decomposition, texture
// and module readers, the lettered cube's face mapping, and the figures make_assets wrote for the build.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "fg/assets/convex_hull.hpp"
#include "fg/assets/decompose.hpp"
#include "fg/assets/mesh.hpp"
#include "fg/assets/textures.hpp"
#include "fg/assets/voxels.hpp"
#include "fg/common/cube_faces.hpp"

namespace fg::assets {
namespace {

// An axis-aligned box as a closed, outward-oriented mesh.
Mesh box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  Mesh m = cube_mesh(1.0);
  for (auto& v : m.vertices) v = lo + (v + Eigen::Vector3d::Constant(0.5)).cwiseProduct(hi - lo);
  m.uvs.clear();
  return m;
}

Mesh merge(const Mesh& a, const Mesh& b) {
  Mesh m = a;
  const int base = static_cast<int>(m.vertices.size());
  m.vertices.insert(m.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (auto t : b.triangles) m.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  return m;
}

TEST(ConvexHull, OfRandomPointsInACubeContainsThemAll) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 500; ++i) pts.emplace_back(u(rng), u(rng), u(rng));
  for (int c = 0; c < 8; ++c) pts.emplace_back(c & 1 ? 1 : -1, c & 2 ? 1 : -1, c & 4 ? 1 : -1);
  const ConvexHull dut = convex_hull(pts);
  EXPECT_NEAR(dut.volume(), 8.0, 1e-9);
  EXPECT_EQ(dut.vertices.size(), 8u);
  for (const auto& p : pts) EXPECT_TRUE(dut.contains(p, 1e-9));
  EXPECT_FALSE(dut.contains(Eigen::Vector3d(1.01, 0, 0)));
  EXPECT_NEAR(dut.centroid().norm(), 0.0, 1e-9);
}

TEST(ConvexHull, DegenerateInputGivesAnEmptyHull) {
  std::vector<Eigen::Vector3d> flat = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0.5, 0.5, 0}};
  EXPECT_TRUE(convex_hull(flat).triangles.empty());
  EXPECT_TRUE(convex_hull({{0, 0, 0}, {1, 0, 0}}).triangles.empty());
}

TEST(Voxels, MassPropertiesOfABoxMatchTheFormula) {
  const Mesh m = box({-0.02, -0.01, -0.005}, {0.02, 0.01, 0.005});
  EXPECT_NEAR(signed_volume(m), 0.04 * 0.02 * 0.01, 1e-12);
  const VoxelGrid g = voxelize(m, 80);
  const MassProperties mp = mass_properties(g, 1000.0);
  const double mass = 1000.0 * 0.04 * 0.02 * 0.01;
  EXPECT_NEAR(mp.mass, mass, 0.03 * mass);
  EXPECT_NEAR(mp.com.norm(), 0.0, 2e-4);
  const double ixx = mass / 12.0 * (0.02 * 0.02 + 0.01 * 0.01);
  const double izz = mass / 12.0 * (0.04 * 0.04 + 0.02 * 0.02);
  EXPECT_NEAR(mp.inertia(0, 0), ixx, 0.06 * ixx);
  EXPECT_NEAR(mp.inertia(2, 2), izz, 0.06 * izz);
  EXPECT_NEAR(mp.inertia(0, 1), 0.0, 0.01 * izz);
}

TEST(Voxels, OverlappingShellsCountOnce) {
  // Two overlapping boxes (like a multi-part model): the union's volume, not the sum or the difference.
  const Mesh m = merge(box({0, 0, 0}, {2, 1, 1}), box({1, 0, 0}, {3, 1, 1}));
  const VoxelGrid g = voxelize(m, 60);
  EXPECT_NEAR(g.volume(), 3.0, 0.1);
}

TEST(Decompose, AnLShapeSplitsAndKeepsItsNotch) {
  // An L: the single hull fills the notch (1/3 false volume); the pieces must not.
  const Mesh m = merge(box({0, 0, 0}, {2, 1, 1}), box({0, 1, 0}, {1, 2, 1}));
  const VoxelGrid g = voxelize(m, 40);
  DecomposeOptions opt;
  opt.max_pieces = 8;
  const Decomposition dut = decompose(m, g, opt);
  EXPECT_GE(dut.pieces.size(), 2u);
  EXPECT_NEAR(dut.single_hull_false, 0.5 / 3.0, 0.04);  // the hull adds half the notch: 0.5 to a solid 3.0
  EXPECT_LT(dut.union_false, 0.05);
  EXPECT_LT(dut.union_missing, 0.05);
  // A point in the notch that the single hull covers is outside every piece.
  const Eigen::Vector3d notch(1.3, 1.3, 0.5);
  EXPECT_TRUE(convex_hull(m.vertices).contains(notch));
  for (const auto& p : dut.pieces) EXPECT_FALSE(p.contains(notch, 0.0));
}

TEST(BunnyModule, ParsesPositionsAndCells) {
  const std::string js =
      "exports.positions=[[0,0,0],[1,0,0],[0,1,0],[0,0,1.5e0]];\nexports.cells=[[0,2,1],[0,1,3],[1,2,3],[0,3,2]]";
  const Mesh m = parse_bunny_module(js);
  ASSERT_EQ(m.vertices.size(), 4u);
  ASSERT_EQ(m.triangles.size(), 4u);
  EXPECT_DOUBLE_EQ(m.vertices[3].z(), 1.5);
  EXPECT_EQ(m.triangles[1][2], 3);
}

TEST(BunnyModule, RejectsMalformedInput) {
  EXPECT_THROW(parse_bunny_module("exports.cells=[[0,1,2]]"), std::runtime_error);
  EXPECT_THROW(parse_bunny_module("exports.positions=[[0,0,0],[1,0"), std::runtime_error);
  EXPECT_THROW(parse_bunny_module("exports.positions=[[0,0,0],[1,0,0],[0,1,0],[0,0,1]];exports.cells=[[0,1,9],"
                                  "[0,1,2],[0,2,3],[1,2,3]]"),
               std::runtime_error);  // index out of range
  EXPECT_THROW(parse_bunny_module("exports.positions=[[0,0,x]]"), std::runtime_error);
}

TEST(Tga, ReadsUncompressedAndRejectsOtherKinds) {
  const std::string path = (std::filesystem::temp_directory_path() / "fg_sim_test.tga").string();
  {
    std::ofstream f(path, std::ios::binary);
    const unsigned char header[18] = {0, 0, 2, 0, 0, 0, 0, 0, 0, 0, 0, 0, 2, 0, 1, 0, 24, 0};
    f.write(reinterpret_cast<const char*>(header), 18);
    const unsigned char px[6] = {255, 0, 0, 0, 0, 255};  // BGR: blue, red (bottom row first)
    f.write(reinterpret_cast<const char*>(px), 6);
  }
  const cv::Mat img = read_tga(path);
  ASSERT_EQ(img.cols, 2);
  ASSERT_EQ(img.rows, 1);
  EXPECT_EQ(img.at<cv::Vec3b>(0, 0), cv::Vec3b(255, 0, 0));
  EXPECT_EQ(img.at<cv::Vec3b>(0, 1), cv::Vec3b(0, 0, 255));
  {
    std::ofstream f(path, std::ios::binary);
    const unsigned char header[18] = {0, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 2, 0, 1, 0, 8, 0};  // colour-mapped
    f.write(reinterpret_cast<const char*>(header), 18);
  }
  EXPECT_THROW(read_tga(path), std::runtime_error);
  std::filesystem::remove(path);
}

TEST(LetteredCube, EachFaceShowsItsLetterCell) {
  // Face i of fg::cube_faces() (A..F) must map to atlas cell i: check the UVs of the quad whose
  // vertices lie on that face's plane.
  const Mesh m = cube_mesh(0.05);
  ASSERT_TRUE(m.has_uvs());
  const auto& faces = fg::cube_faces();
  for (int i = 0; i < 6; ++i) {
    const Eigen::Vector3d n = faces[static_cast<size_t>(i)].normal;
    const Eigen::Vector3d up = faces[static_cast<size_t>(i)].up;
    Eigen::Vector2d uv_sum(0, 0);
    int count = 0;
    double top_t = -1, bottom_t = 2, top_dot = -1, bottom_dot = 1;
    for (size_t v = 0; v < m.vertices.size(); ++v) {
      if (std::abs(m.vertices[v].dot(n) - 0.025) > 1e-9) continue;
      // Only the 4 vertices of this face's own quad (vertices are not shared between faces).
      if (v / 4 != static_cast<size_t>(i)) continue;
      uv_sum += m.uvs[v];
      ++count;
      const double d = m.vertices[v].dot(up);
      if (d > top_dot - 1e-12) top_dot = d, top_t = m.uvs[v].y();
      if (d < bottom_dot + 1e-12) bottom_dot = d, bottom_t = m.uvs[v].y();
    }
    ASSERT_EQ(count, 4) << "face " << faces[static_cast<size_t>(i)].letter;
    const Eigen::Vector2d c = uv_sum / 4.0;
    EXPECT_EQ(static_cast<int>(c.x() * 3.0), i % 3);
    EXPECT_EQ(static_cast<int>((1.0 - c.y()) * 2.0), i / 3);
    EXPECT_GT(top_t, bottom_t);  // the letter's up is the face's up (v grows upward in the image)
  }
  const cv::Mat atlas = cube_atlas(64);
  EXPECT_EQ(atlas.cols, 192);
  EXPECT_EQ(atlas.rows, 128);
}

TEST(GeneratedObjects, AreHandSizedWithRealisticMassAndDecomposed) {
  const std::string path = std::string(FG_SIM_TEST_MODELS_DIR) + "/assets/objects.json";
  std::ifstream f(path);
  ASSERT_TRUE(f) << path << " missing: build target fg_assets";
  const auto j = nlohmann::json::parse(f);
  for (const char* name : {"cube", "sphere", "truck", "duck", "bunny"}) {
    ASSERT_TRUE(j.contains(name)) << name;
    const auto& o = j[name];
    ASSERT_TRUE(o["ok"].get<bool>()) << name << ": " << o.dump();
    const double size = std::max({o["size_m"][0].get<double>(), o["size_m"][1].get<double>(), o["size_m"][2].get<double>()});
    EXPECT_GE(size, 0.049) << name;
    EXPECT_LE(size, 0.070) << name;
    const double mass = o["mass_kg"].get<double>();
    EXPECT_GT(mass, 0.015) << name;
    EXPECT_LT(mass, 0.150) << name;
    // Inertia of a 5-7 cm, 15-150 g object: about m (size/2)^2 / 3 .. / 10.
    const double ixx = o["inertia_kgm2"][0][0].get<double>();
    EXPECT_GT(ixx, mass * size * size / 80.0) << name;
    EXPECT_LT(ixx, mass * size * size / 4.0) << name;
  }
  for (const char* name : {"truck", "duck", "bunny"}) {
    const auto& o = j[name];
    EXPECT_GE(o["pieces"].get<int>(), 4) << name;
    // The pieces remove most of what a single convex hull would fill in (ears, neck, cab, wheel gaps).
    EXPECT_LT(o["pieces_false_volume"].get<double>(), 0.5 * o["single_hull_false_volume"].get<double>()) << name;
    EXPECT_LT(o["pieces_missing_volume"].get<double>(), 0.12) << name;
  }
}


// The sphere's texture must change under every turn about its pole (the equirectangular image shifted by
// a whole number of columns), or the tracker cannot tell such a turn: the bands and meridians repeat every
// 60 deg, the spots break that and every other symmetry.
TEST(SphereTexture, NoTurnAboutThePoleLooksTheSame) {
  const cv::Mat tex = sphere_texture(512, 256);
  ASSERT_EQ(tex.cols, 512);
  ASSERT_EQ(tex.rows, 256);
  double least = 1e9;
  int worst_deg = 0;
  for (int deg = 15; deg <= 345; deg += 15) {
    const int shift = deg * tex.cols / 360;
    cv::Mat turned;
    cv::hconcat(tex.colRange(shift, tex.cols), tex.colRange(0, shift), turned);
    cv::Mat diff;
    cv::absdiff(tex, turned, diff);
    cv::Mat grey;
    cv::transform(diff, grey, cv::Matx13f(1.F, 1.F, 1.F));  // summed over the channels
    const double changed = cv::countNonZero(grey > 90) / static_cast<double>(grey.total());
    if (changed < least) least = changed, worst_deg = deg;
  }
  // A spot is about 0.6 % of the image; every turn must move several of them onto something else.
  EXPECT_GT(least, 0.02) << "a turn of " << worst_deg << " deg leaves the texture almost unchanged";
}

}  // namespace
}  // namespace fg::assets
