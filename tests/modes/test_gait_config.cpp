// Gait parameters from JSON (controller / mode_characterize --gait FILE): every GaitConfig field is a key,
// overrides apply on top of a base gait, and bad files are errors that name the problem.
#include <cstdio>
#include <fstream>
#include <string>
#include <unistd.h>

#include <gtest/gtest.h>

#include "fg/modes/gait_config_io.hpp"
#include "fg/modes/model_q_modes.hpp"

namespace fg::modes {
namespace {

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name + "_" + std::to_string(::getpid()) + ".json";
  std::ofstream(path) << text;
  return path;
}

TEST(GaitConfigFile, OverridesApplyOverTheBaseAndTheRestIsKept) {
  const GaitConfig base = gait_for("sphere");
  const std::string path =
      write_temp("gait_ok", R"({"pair_swing_current": 0.3, "servo_check_window": 6, "roll_correct_in_pinch": false})");
  const GaitConfig g = load_gait_overrides(path, base);
  EXPECT_DOUBLE_EQ(g.pair_swing_current, 0.3);
  EXPECT_EQ(g.servo_check_window, 6);
  EXPECT_FALSE(g.roll_correct_in_pinch);
  EXPECT_EQ(g.roll_by_fingers, base.roll_by_fingers);
  EXPECT_EQ(g.grasp_pair_first, base.grasp_pair_first);
  EXPECT_DOUBLE_EQ(g.axle_z, base.axle_z);
  std::remove(path.c_str());
}

TEST(GaitConfigFile, EveryFieldRoundTripsThroughItsKey) {
  // Change every key of the dump and load it back: each must land in its own field (a key bound to the
  // wrong field, or a field left unbound, shows up as a difference).
  const nlohmann::json dump = gait_to_json(GaitConfig{});
  EXPECT_GE(dump.size(), 95u);
  nlohmann::json changed = dump;
  int i = 0;
  for (auto& [key, value] : changed.items()) {
    ++i;
    if (value.is_boolean()) value = !value.get<bool>();
    else if (value.is_number_integer()) value = value.get<int64_t>() + i;
    else value = value.get<double>() + 0.001 * i;
  }
  const std::string path = write_temp("gait_all", changed.dump());
  const nlohmann::json back = gait_to_json(load_gait_overrides(path, GaitConfig{}));
  EXPECT_EQ(back, changed);
  std::remove(path.c_str());
}

TEST(GaitConfigFile, BadFilesAreErrorsThatNameTheProblem) {
  const std::string unknown = write_temp("gait_unknown", R"({"pair_curent": 0.5})");
  const std::string type = write_temp("gait_type", R"({"pair_current": "strong"})");
  const std::string broken = write_temp("gait_broken", R"({"pair_current": )");
  for (const auto& [path, needle] : {std::pair{unknown, std::string("pair_curent")}, std::pair{type, std::string("pair_current")},
                                     std::pair{broken, std::string("gait_broken")},
                                     std::pair{std::string("/no/such/gait.json"), std::string("gait.json")}}) {
    try {
      load_gait_overrides(path, GaitConfig{});
      ADD_FAILURE() << "no error for " << path;
    } catch (const fg::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  }
  for (const auto& p : {unknown, type, broken}) std::remove(p.c_str());
}

}  // namespace
}  // namespace fg::modes
