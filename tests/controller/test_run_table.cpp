// The several-run table (summarize_runs, scripts/fig11.sh): successes, means over the successful runs,
// and run folders whose summary is missing, malformed or incomplete counted as failures, with why.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>

#include "fg/controller/run_table.hpp"

namespace {
using namespace fg::controller;
namespace fs = std::filesystem;

class RunTable : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("fg_run_table_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  std::string run(const std::string& name, const std::string& summary) {
    const fs::path d = root_ / name;
    fs::create_directories(d);
    if (!summary.empty()) std::ofstream(d / "summary.json") << summary;
    return d.string();
  }
  fs::path root_;
};

TEST_F(RunTable, MeansAreOverTheSuccessfulRunsPerObject) {
  std::vector<RunRecord> runs = {
      read_run(run("c1", R"({"object":"cube","goal":"B","success":true,"final_err_deg":1.0,"plan_time_s":0.002,
                            "total_time_s":20.0,"drops":0,"reason":"goal reached"})")),
      read_run(run("c2", R"({"object":"cube","goal":"C","success":true,"final_err_deg":3.0,"plan_time_s":0.004,
                            "total_time_s":40.0,"drops":0,"reason":"goal reached"})")),
      read_run(run("c3", R"({"object":"cube","goal":"D","success":false,"final_err_deg":30.0,"plan_time_s":0.1,
                            "total_time_s":90.0,"drops":1,"reason":"dropped"})")),
      read_run(run("t1", R"({"object":"truck","goal":"0.9,0,0,0.4","success":false,"reason":"refused: out of reach"})")),
  };
  for (const auto& r : runs) EXPECT_TRUE(r.readable) << r.dir << ": " << r.reason;
  const auto f = summarize_runs(runs);
  ASSERT_EQ(f.size(), 3u);
  EXPECT_EQ(f[0].object, "cube");
  EXPECT_EQ(f[0].runs, 3);
  EXPECT_EQ(f[0].successes, 2);
  EXPECT_EQ(f[0].drops, 1);
  EXPECT_DOUBLE_EQ(f[0].err_deg, 2.0);
  EXPECT_DOUBLE_EQ(f[0].err_max_deg, 3.0);
  EXPECT_DOUBLE_EQ(f[0].plan_s, 0.003);
  EXPECT_DOUBLE_EQ(f[0].total_s, 30.0);
  EXPECT_DOUBLE_EQ(f[0].err_all_deg, 34.0 / 3.0);
  // A refused task: no success, no error known, so no mean at all.
  EXPECT_EQ(f[1].object, "truck");
  EXPECT_EQ(f[1].successes, 0);
  EXPECT_TRUE(std::isnan(f[1].err_deg));
  EXPECT_TRUE(std::isnan(f[1].err_all_deg));
  EXPECT_EQ(f[2].object, "all");
  EXPECT_EQ(f[2].runs, 4);
  EXPECT_EQ(f[2].successes, 2);
  EXPECT_EQ(run_table_last_line(f[2]),
            "runs=4 success=2 drops=1 unreadable=0 mean_err_deg=2.00 max_err_deg=3.00 mean_plan_s=0.0030 "
            "mean_total_s=30.0");
  const std::string table = format_run_table(f);
  EXPECT_NE(table.find("cube"), std::string::npos);
  EXPECT_NE(table.find("2/3"), std::string::npos);
  EXPECT_NE(table.find("0/1"), std::string::npos);
}

TEST_F(RunTable, ABadSummaryIsAFailureThatSaysWhy) {
  const RunRecord missing = read_run(run("none", ""));
  EXPECT_FALSE(missing.readable);
  EXPECT_NE(missing.reason.find("no summary.json"), std::string::npos) << missing.reason;
  const RunRecord malformed = read_run(run("bad", "{\"object\": \"cube\", \"success\": tru"));
  EXPECT_FALSE(malformed.readable);
  EXPECT_NE(malformed.reason.find("cannot be parsed"), std::string::npos) << malformed.reason;
  const RunRecord array = read_run(run("array", "[1, 2]"));
  EXPECT_FALSE(array.readable);
  const RunRecord no_verdict = read_run(run("nov", R"({"object":"cube","final_err_deg":1.0})"));
  EXPECT_FALSE(no_verdict.readable);
  EXPECT_NE(no_verdict.reason.find("no success verdict"), std::string::npos) << no_verdict.reason;
  // Hostile figures: a success without a usable error is not counted as one; strings where numbers go
  // are ignored.
  const RunRecord hollow = read_run(run("hollow", R"({"object":"cube","success":true,"final_err_deg":"1",
                                                      "total_time_s":"x","drops":"many"})"));
  EXPECT_TRUE(hollow.readable);
  EXPECT_FALSE(hollow.success);
  EXPECT_NE(hollow.reason.find("no final_err_deg"), std::string::npos) << hollow.reason;
  EXPECT_EQ(hollow.drops, 0);
  const auto f = summarize_runs({missing, malformed, array, no_verdict, hollow});
  ASSERT_EQ(f.size(), 3u);  // "?" (no object read), "cube", "all"
  EXPECT_EQ(f.back().runs, 5);
  EXPECT_EQ(f.back().unreadable, 4);
  EXPECT_EQ(f.back().successes, 0);
  EXPECT_EQ(run_table_last_line(f.back()).rfind("runs=5 success=0 drops=0 unreadable=4 mean_err_deg=nan", 0), 0u)
      << run_table_last_line(f.back());
}

// The per-run plot: a PNG of its size with a dot of the success colour where a successful run's error
// is, and a failure off the scale marked at the top; a path it cannot write is a false, not a throw.
TEST_F(RunTable, PlotsEachRunsErrorPerObject) {
  RunRecord ok;
  ok.readable = true;
  ok.object = "cube";
  ok.success = true;
  ok.final_err_deg = 1.0;
  RunRecord far = ok;
  far.object = "sphere";
  far.success = false;
  far.final_err_deg = 90.0;
  RunRecord unknown;  // unreadable
  unknown.object = "sphere";
  const std::string png = (root_ / "runs.png").string();
  ASSERT_TRUE(plot_runs({ok, far, unknown}, png, "test"));
  const cv::Mat img = cv::imread(png);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 1000);
  EXPECT_EQ(img.rows, 640);
  // Green (BGR 60,170,60) pixels in the cube's column, low down; red (40,40,210) near the sphere column's top.
  auto count = [&](cv::Rect r, cv::Vec3b c) {
    int n = 0;
    for (int y = r.y; y < r.y + r.height; ++y) {
      for (int x = r.x; x < r.x + r.width; ++x) n += img.at<cv::Vec3b>(y, x) == c ? 1 : 0;
    }
    return n;
  };
  EXPECT_GT(count({80, 420, 445, 140}, {60, 170, 60}), 20);
  EXPECT_GT(count({525, 80, 445, 40}, {40, 40, 210}), 10);
  EXPECT_EQ(count({80, 80, 445, 480}, {40, 40, 210}), 0);  // no failure in the cube's column
  EXPECT_FALSE(plot_runs({ok}, (root_ / "no_such_dir" / "runs.png").string(), "test"));
}

}  // namespace
