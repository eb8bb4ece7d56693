// Offscreen rendering of a scene: the picture shows the cube's lettered faces from the fixed camera.
// Skipped (not failed) where no OpenGL context can be made at all.
#include <gtest/gtest.h>

#include "fg/sim/hand_sim.hpp"
#include "fg/sim/offscreen_renderer.hpp"

namespace fg::sim {
namespace {

TEST(OffscreenRenderer, DrawsTheCubeFromTheFixedCamera) {
  SimConfig c;
  c.object = "cube";
  c.models_dir = FG_SIM_TEST_MODELS_DIR;
  HandSim sim(c);
  std::unique_ptr<OffscreenRenderer> dut;
  try {
    dut = std::make_unique<OffscreenRenderer>(sim.model(), 320, 240);
  } catch (const RenderError& e) {
    GTEST_SKIP() << "no OpenGL context here: " << e.what();
  }
  const auto rgb = dut->render(sim.data(), "fixed");
  ASSERT_EQ(rgb.size(), 320u * 240u * 3u);
  // Face E (-y) faces the fixed camera: its light magenta (R and B high, G lower) fills a patch.
  int magenta = 0, lit = 0;
  for (size_t i = 0; i < rgb.size(); i += 3) {
    const int r = rgb[i], g = rgb[i + 1], b = rgb[i + 2];
    if (r + g + b > 60) ++lit;
    if (r > 120 && b > 120 && g < 0.8 * r && g < 0.8 * b) ++magenta;
  }
  EXPECT_GT(lit, 320 * 240 / 10);
  EXPECT_GT(magenta, 300);
  EXPECT_THROW(dut->render(sim.data(), "no_such_camera"), RenderError);
}

}  // namespace
}  // namespace fg::sim
