#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include "fg/controller/trajectories.hpp"

namespace fg {
namespace {

namespace fs = std::filesystem;

// A run folder with a trajectory.csv: samples (t, yaw deg, y mm), the rest zero.
std::string write_run(const std::string& name, const std::vector<std::array<double, 3>>& samples) {
  const fs::path dir = fs::temp_directory_path() / ("fg_traj_" + std::to_string(::getpid()) + "_" + name);
  fs::create_directories(dir);
  std::ofstream f(dir / "trajectory.csv");
  f << "t_s,phase,mode,goal_index,truth_roll_deg,truth_pitch_deg,truth_yaw_deg,truth_x_mm,truth_y_mm,truth_z_mm,"
       "est_roll_deg,est_pitch_deg,est_yaw_deg,est_x_mm,est_y_mm,est_z_mm\n";
  for (const auto& s : samples) {
    f << s[0] << ",3,5,0,0,0," << s[1] << ",1," << s[2] << ",-130,,,,,,\n";
  }
  return dir.string();
}

TEST(Trajectories, ReadsARunAsContinuousAnglesAndPositionsFromItsStart) {
  // Yaw through 180 deg: the table's -179 after 179 is drawn as 181.
  const std::string d = write_run("a", {{0.0, 170.0, 5.0}, {0.5, 179.0, 6.0}, {1.0, -179.0, 8.0}});
  const auto r = controller::read_run_trajectory(d);
  ASSERT_EQ(r.t.size(), 3u);
  EXPECT_NEAR(r.rpy[2].z(), 181.0, 1e-6);
  EXPECT_NEAR(r.pos[0].y(), 0.0, 1e-9);
  EXPECT_NEAR(r.pos[2].y(), 3.0, 1e-9);
  EXPECT_EQ(r.mode[1], 5);
  EXPECT_EQ(r.label, fs::path(d).filename().string());
  fs::remove_all(d);
}

TEST(Trajectories, TheMeanStopsAtTheShortestRunAndAveragesOrientations) {
  const std::string a = write_run("m1", {{0.0, 10.0, 0.0}, {1.0, 30.0, 2.0}, {2.0, 50.0, 4.0}});
  const std::string b = write_run("m2", {{0.0, -10.0, 0.0}, {1.0, 10.0, 4.0}});
  const std::vector<controller::RunTrajectory> runs = {controller::read_run_trajectory(a),
                                                       controller::read_run_trajectory(b)};
  const auto m = controller::mean_trajectory(runs, 0.5);
  ASSERT_EQ(m.t.size(), 3u);  // 0, 0.5, 1.0: the second run ends at 1 s
  EXPECT_NEAR(m.t.back(), 1.0, 1e-9);
  EXPECT_NEAR(m.rpy[0].z(), 0.0, 1e-6);   // mean of +10 and -10 deg of yaw
  EXPECT_NEAR(m.rpy[1].z(), 0.0, 1e-6);   // each run held at its last sample (t 0)
  EXPECT_NEAR(m.rpy[2].z(), 20.0, 1e-6);  // 30 and 10
  EXPECT_NEAR(m.pos[2].y(), 3.0, 1e-9);
  EXPECT_THROW(controller::mean_trajectory(runs, 0.0), std::invalid_argument);
  EXPECT_TRUE(controller::mean_trajectory({}, 0.5).t.empty());
  const std::string png = (fs::temp_directory_path() / ("fg_traj_" + std::to_string(::getpid()) + ".png")).string();
  EXPECT_TRUE(controller::plot_run_trajectories(runs, png, "two runs"));
  EXPECT_GT(fs::file_size(png), 1000u);
  EXPECT_FALSE(controller::plot_run_trajectories(runs, "/nonexistent-dir/x.png", "two runs"));
  fs::remove(png);
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(Trajectories, AMissingOrMalformedTableIsAnErrorNamingIt) {
  EXPECT_THROW(controller::read_run_trajectory("/nonexistent-run"), std::runtime_error);
  const std::string d = write_run("bad", {{0.0, 1.0, 0.0}});
  {
    std::ofstream f(d + "/trajectory.csv", std::ios::app);
    f << "0.5,3,5,0,0,0,nan,1,2,3,,,,,,\n";
  }
  try {
    controller::read_run_trajectory(d);
    ADD_FAILURE() << "a NaN angle was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("trajectory.csv:3: malformed line"), std::string::npos) << e.what();
  }
  const std::string empty = write_run("empty", {});
  EXPECT_THROW(controller::read_run_trajectory(empty), std::runtime_error);
  fs::remove_all(d);
  fs::remove_all(empty);
}

}  // namespace
}  // namespace fg
