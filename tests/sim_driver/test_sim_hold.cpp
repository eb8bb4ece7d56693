// Scripted grasps hold each object against gravity for 10 s with the pairs that suit it (the cube, the
// sphere and the truck by either opposing pair alone; the duck and the bunny by the rotary pair), with
// less than 1 mm of slip at the holding pads. Lockstep in-process, no network.
#include <algorithm>
#include <cmath>
#include <ostream>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "fg/sim/grasp.hpp"
#include "fg/sim/hand_sim.hpp"

namespace fg::sim {
namespace {

struct Case {
  std::string object;
  HoldPair pair;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.object << "/" << to_string(c.pair); }

class Hold : public ::testing::TestWithParam<Case> {};

TEST_P(Hold, TenSecondsWithoutSlip) {
  SimConfig c;
  c.object = GetParam().object;
  c.models_dir = FG_SIM_TEST_MODELS_DIR;
  HandSim sim(c);
  const HoldResult r = run_hold_trial(&sim, GetParam().pair, 10.0);
  EXPECT_FALSE(r.dropped);
  EXPECT_FALSE(r.contact_lost);
  EXPECT_LT(r.slip_mm, 1.0);
  EXPECT_LT(r.displacement_mm, 1.0);
  EXPECT_GE(r.sim_seconds, 10.0);
  EXPECT_GE(r.contacts_end, 2);
  EXPECT_EQ(sim.sim_warnings(), 0);
  // The object hangs below the palm, between the fingers.
  const auto o = sim.object_state();
  EXPECT_LT(o.pose.position[2], -0.10);
  EXPECT_GT(o.pose.position[2], -0.15);
  RecordProperty("slip_um", static_cast<int>(r.slip_mm * 1000));
}

std::vector<Case> cases() {
  std::vector<Case> out;
  for (const std::string o : {"cube", "sphere", "truck", "duck", "bunny"}) {
    for (HoldPair p : suitable_holds(o)) out.push_back({o, p});
  }
  return out;
}

INSTANTIATE_TEST_SUITE_P(SuitableHolds, Hold, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           return info.param.object + "_" + to_string(info.param.pair);
                         });

TEST(Hold, CubeIsHeldByEachOpposingPairAlone) {
  const auto holds = suitable_holds("cube");
  EXPECT_NE(std::find(holds.begin(), holds.end(), HoldPair::kRotaryPair), holds.end());
  EXPECT_NE(std::find(holds.begin(), holds.end(), HoldPair::kPushPair), holds.end());
}

TEST(Hold, PadContactPointsLieOnTheObjectWhereThePairHoldsIt) {
  // The sphere (radius 27.5 mm) pinched by the rotary pair: pads 1 and 2 touch it on its surface, on
  // opposite sides along x; pads 3 and 4 (open) touch nothing.
  SimConfig c;
  c.object = "sphere";
  c.models_dir = FG_SIM_TEST_MODELS_DIR;
  HandSim sim(c);
  Vec3 p{};
  for (int f = 1; f <= 4; ++f) EXPECT_FALSE(sim.pad_contact_point(f, &p)) << "finger " << f << " before the grasp";
  const HoldResult r = run_hold_trial(&sim, HoldPair::kRotaryPair, 2.0);
  ASSERT_FALSE(r.dropped);
  const Vec3 centre = sim.object_state().pose.position;
  double side[2] = {0.0, 0.0};
  for (int f = 1; f <= 2; ++f) {
    ASSERT_TRUE(sim.pad_contact_point(f, &p)) << "finger " << f;
    const double dx = p[0] - centre[0], dy = p[1] - centre[1], dz = p[2] - centre[2];
    EXPECT_NEAR(std::sqrt(dx * dx + dy * dy + dz * dz), 0.0275, 0.001) << "finger " << f;
    side[f - 1] = dx;
  }
  EXPECT_LT(side[0] * side[1], 0.0);  // opposite sides
  for (int f = 3; f <= 4; ++f) EXPECT_FALSE(sim.pad_contact_point(f, &p)) << "finger " << f;
}

TEST(Hold, OpenHandDropsTheObjectOnceTheStandIsLowered) {
  // The check that the hold tests can fail: without a grasp the object falls and is reported dropped.
  SimConfig c;
  c.object = "cube";
  c.models_dir = FG_SIM_TEST_MODELS_DIR;
  HandSim sim(c);
  sim.schedule_pedestal_retraction(0.1);
  sim.step_for(2.5);
  EXPECT_TRUE(sim.dropped());
  EXPECT_TRUE(sim.object_state().dropped);
  EXPECT_EQ(sim.object_hand_contacts(), 0);
}

// The stand is a mocap body: after the placement it may only go down, straight down, so it supports the
// object by contact and never pushes it (the object moves only through contact physics).
TEST(Hold, TheStandOnlyEverMovesStraightDown) {
  SimConfig c;
  c.object = "cube";
  c.models_dir = FG_SIM_TEST_MODELS_DIR;
  HandSim sim(c);
  const mjModel* m = sim.model();
  const int body = mj_name2id(m, mjOBJ_BODY, "pedestal");
  ASSERT_GE(body, 0);
  const int id = m->body_mocapid[body];
  ASSERT_GE(id, 0);
  const mjtNum* p = sim.data()->mocap_pos + 3 * id;
  const double x0 = p[0], y0 = p[1], z0 = p[2];
  double z = z0;
  sim.schedule_pedestal_retraction(0.3);
  for (int k = 0; k < 2000; ++k) {  // 2 s: waiting, then the whole retraction
    sim.step_for(0.001);
    ASSERT_EQ(p[0], x0);
    ASSERT_EQ(p[1], y0);
    ASSERT_LE(p[2], z) << "the stand rose at step " << k;
    z = p[2];
  }
  EXPECT_NEAR(z, z0 - c.pedestal_retract_distance, 1e-9);  // it did go all the way down
  EXPECT_TRUE(sim.pedestal_clear());
}

}  // namespace
}  // namespace fg::sim
