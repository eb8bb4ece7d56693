// Every scene loads with no MuJoCo error or warning, has what the driver needs, starts with its object
// resting on the stand, and stands still (no divergence, no drift) before the hand moves.
#include <cmath>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "fg/sim/hand_sim.hpp"
#include "fg/sim/mujoco_handlers.hpp"

namespace fg::sim {
namespace {

class Scene : public ::testing::TestWithParam<std::string> {};

SimConfig config_for(const std::string& object) {
  SimConfig c;
  c.object = object;
  c.models_dir = FG_SIM_TEST_MODELS_DIR;
  return c;
}

TEST_P(Scene, LoadsWithoutWarning) {
  const int64_t before = mujoco_warning_count();
  HandSim dut(config_for(GetParam()));
  EXPECT_EQ(dut.load_warning(), "");
  EXPECT_EQ(mujoco_warning_count(), before);
  EXPECT_EQ(dut.sim_warnings(), 0);
  const mjModel* m = dut.model();
  EXPECT_DOUBLE_EQ(m->opt.timestep, 0.001);
  EXPECT_EQ(m->opt.cone, mjCONE_ELLIPTIC);
  EXPECT_EQ(m->nu, 4);
  // No finger joint sensor exists: the real hand has none.
  EXPECT_EQ(m->nsensor, 0);
}

TEST_P(Scene, ObjectStartsOnTheStandAndStaysThere) {
  HandSim dut(config_for(GetParam()));
  const mjModel* m = dut.model();
  const int ped = mj_name2id(m, mjOBJ_BODY, "pedestal");
  ASSERT_GE(ped, 0);
  // The stand's top (its body origin) is where the object's lowest point is.
  EXPECT_NEAR(m->body_pos[3 * ped + 2], dut.object_lowest_z(), 5e-4);
  const Pose start = dut.object_state().pose;
  dut.step_for(1.0);  // hand open, no command: the object sits on its stand
  const Pose after = dut.object_state().pose;
  double d = 0;
  for (int i = 0; i < 3; ++i) d += (after.position[i] - start.position[i]) * (after.position[i] - start.position[i]);
  EXPECT_LT(std::sqrt(d), 1e-3);
  EXPECT_FALSE(dut.dropped());
  EXPECT_FALSE(dut.diverged());
  EXPECT_EQ(dut.sim_warnings(), 0);
}

TEST_P(Scene, ExposesHandGeometryForTheRenderer) {
  HandSim dut(config_for(GetParam()));
  const auto geoms = dut.hand_geoms();
  int fingers = 0, palm = 0;
  for (const auto& g : geoms) {
    EXPECT_TRUE(g.type == mjGEOM_SPHERE || g.type == mjGEOM_CAPSULE || g.type == mjGEOM_CYLINDER ||
                g.type == mjGEOM_BOX)
        << g.name;
    fingers += g.group == GeomGroup::kFinger;
    palm += g.group == GeomGroup::kPalm;
  }
  EXPECT_EQ(fingers, 12);  // 4 fingers x (proximal, distal, pad)
  EXPECT_EQ(palm, 4);      // palm, two 3-4 mounts, rotating base
  EXPECT_LE(geoms.size(), 48u);
}

INSTANTIATE_TEST_SUITE_P(AllObjects, Scene, ::testing::Values("cube", "sphere", "truck", "duck", "bunny"));

// Model parameters (a heavier object here) can be varied, and the object placed, before the first step;
// after it the object moves only by contact.
TEST(SceneVariation, ModelEditsAndPlacementOnlyBeforeTheFirstStep) {
  HandSim sim(config_for("cube"));
  const int body = mj_name2id(sim.model(), mjOBJ_BODY, "object");
  ASSERT_GE(body, 0);
  const double mass = sim.model()->body_mass[body];
  sim.modify_model([body](mjModel* m) { m->body_mass[body] *= 1.5; });
  EXPECT_DOUBLE_EQ(sim.model()->body_mass[body], 1.5 * mass);
  EXPECT_THROW(sim.modify_model({}), SimError);
  sim.step(1);
  EXPECT_THROW(sim.modify_model([](mjModel* m) { m->opt.timestep *= 2; }), SimError);
  EXPECT_THROW(sim.place_object(Pose{}), SimError) << "after the first step the object moves only by contact";
  sim.reset();
  EXPECT_NO_THROW(sim.place_object(sim.object_state().pose));
  EXPECT_DOUBLE_EQ(sim.model()->body_mass[body], 1.5 * mass);
}

TEST(SceneErrors, MissingFileAndUnknownObjectAreClearErrors) {
  SimConfig c = config_for("cube");
  c.object = "teapot";
  EXPECT_THROW(HandSim{c}, SimError);
  c = config_for("cube");
  c.models_dir = "/nonexistent-dir";
  try {
    HandSim dut(c);
    FAIL() << "expected SimError";
  } catch (const SimError& e) {
    EXPECT_NE(std::string(e.what()).find("not found"), std::string::npos);
  }
}

}  // namespace
}  // namespace fg::sim

namespace fg::sim {
namespace {

TEST(Divergence, IsDetectedLatchedAndCounted) {
  SimConfig c;
  c.object = "cube";
  c.models_dir = FG_SIM_TEST_MODELS_DIR;
  HandSim dut(c);
  // Break the model on purpose: a huge step for these stiff flexures and contacts blows up.
  mjModel* m = const_cast<mjModel*>(dut.model());
  m->opt.timestep = 0.2;
  for (int j = 0; j < m->njnt; ++j) m->jnt_stiffness[j] *= 1e4;
  HandGoals g = CommandFilter().initial_goals();
  g[kMotorRotaryPair].position = 2.0;
  g[kMotorRotaryPair].current_limit = 3.0;
  dut.set_goals(g);
  for (int i = 0; i < 200 && !dut.diverged(); ++i) dut.step(1);
  EXPECT_TRUE(dut.diverged());
  EXPECT_EQ(dut.divergences(), 1);
  EXPECT_GT(dut.sim_warnings(), 0);
  dut.step(5);
  EXPECT_TRUE(dut.diverged());  // latched until reset
  m->opt.timestep = 0.001;
  for (int j = 0; j < m->njnt; ++j) m->jnt_stiffness[j] *= 1e-4;
  dut.reset();
  EXPECT_FALSE(dut.diverged());
}

}  // namespace
}  // namespace fg::sim
