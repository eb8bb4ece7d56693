// Replaying SIM_TRUTH for pictures (render_run): the replayed scene puts every geom, the hand's and the
// object's, exactly where the simulation had it, and a sample that does not fit the scene is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include <mujoco/mujoco.h>

#include "fg/common/bus.hpp"
#include "fg/common/channels.hpp"
#include "fg/common/health.hpp"
#include "fg/common/safe_subscriber.hpp"
#include "fg/sim/driver_node.hpp"
#include "fg/sim/grasp.hpp"
#include "fg/sim/hand_sim.hpp"
#include "fg/sim/truth_replay.hpp"

namespace fg::sim {
namespace {

// The truth a driver publishes after a scripted grasp has moved every finger and the object.
struct Recorded {
  explicit Recorded(const std::string& object) : bus("memq://"), truth(bus, channels::kSimTruth) {
    SimConfig c;
    c.object = object;
    c.models_dir = FG_SIM_TEST_MODELS_DIR;
    sim = std::make_unique<HandSim>(c);
    DriverOptions o;
    node = std::make_unique<DriverNode>(bus, *sim, o);
    const ScriptedGrasp script(grasp_params(object), HoldPair::kRotaryPair);
    sim->schedule_pedestal_retraction(script.pedestal_delay());
    while (sim->time() < 2.5) {
      sim->set_goals(script.goals_at(sim->time()));
      sim->step(1);
    }
    node->tick(static_cast<int64_t>(std::llround(sim->time() * 1e6)));
    bus.poll();
  }
  Bus bus;
  SafeSubscriber<fglcm::sim_truth_t> truth;
  std::unique_ptr<HandSim> sim;
  std::unique_ptr<DriverNode> node;
};

TEST(TruthReplay, PutsEveryGeomWhereTheSimulationHadIt) {
  for (const std::string object : {"cube", "duck"}) {
    Recorded rec(object);
    ASSERT_TRUE(rec.truth.has_message()) << object;
    TruthReplay dut(FG_SIM_TEST_MODELS_DIR, object);
    const TruthReplay reference(FG_SIM_TEST_MODELS_DIR, object);  // never shown: the model's reference pose
    EXPECT_EQ(dut.hand_geoms(), rec.truth.latest().num_geoms);
    dut.show(rec.truth.latest());
    const mjModel* m = rec.sim->model();
    const mjData* d = rec.sim->data();
    ASSERT_EQ(dut.model()->ngeom, m->ngeom);
    double worst_pos = 0.0, worst_rot = 0.0;
    int moved = 0;
    for (int g = 0; g < m->ngeom; ++g) {
      for (int i = 0; i < 3; ++i) {
        worst_pos = std::max(worst_pos, std::abs(dut.data()->geom_xpos[3 * g + i] - d->geom_xpos[3 * g + i]));
      }
      for (int i = 0; i < 9; ++i) {
        worst_rot = std::max(worst_rot, std::abs(dut.data()->geom_xmat[9 * g + i] - d->geom_xmat[9 * g + i]));
      }
      double from_ref = 0.0;  // how far the grasp moved it from the model's reference pose
      for (int i = 0; i < 3; ++i) from_ref += std::abs(dut.data()->geom_xpos[3 * g + i] - reference.data()->geom_xpos[3 * g + i]);
      if (from_ref > 1e-3) ++moved;
    }
    EXPECT_LT(worst_pos, 1e-9) << object;
    EXPECT_LT(worst_rot, 1e-9) << object;
    EXPECT_GT(moved, 5) << object << ": the grasp should have moved fingers and the object";
  }
}

TEST(TruthReplay, RefusesSamplesThatDoNotFit) {
  Recorded rec("cube");
  ASSERT_TRUE(rec.truth.has_message());
  TruthReplay dut(FG_SIM_TEST_MODELS_DIR, "cube");
  fglcm::sim_truth_t t = rec.truth.latest();
  EXPECT_EQ(get_text(t.object_name), "cube");
  fglcm::sim_truth_t other = t;
  std::memset(other.object_name, 0, sizeof(other.object_name));
  std::memcpy(other.object_name, "duck", 4);
  EXPECT_THROW(dut.show(other), ReplayError);
  fglcm::sim_truth_t fewer = t;
  fewer.num_geoms -= 1;
  EXPECT_THROW(dut.show(fewer), ReplayError);
  fglcm::sim_truth_t nan = t;
  nan.geom_position[3][1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(dut.show(nan), ReplayError);
  nan = t;
  nan.object_orientation[0] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(dut.show(nan), ReplayError);
  EXPECT_NO_THROW(dut.show(t));
  EXPECT_THROW(TruthReplay("no/such/dir", "cube"), ReplayError);
}

}  // namespace
}  // namespace fg::sim
