// The figures of several runs at once: reads each run folder's summary.json and prints one line per run,
// then per object the successes, drops, final orientation error, planning and total time (the paper's
// Fig. 11 table), and a last line of key=value figures over all runs.
//
//   summarize_runs RUN_DIR... [--csv FILE] [--png FILE]
//
// A folder without a readable summary counts as a failed run and is named. Exit codes: 0 the table was
// printed, 2 bad flags or a --csv or --png file that cannot be written (the table is still printed), 3 no folder
// held a readable summary.
#include <cstdio>
#include <fstream>

#include <CLI/CLI.hpp>

#include "fg/common/main_guard.hpp"
#include "fg/common/log.hpp"
#include "fg/controller/run_table.hpp"

namespace {
using namespace fg;

std::string csv_field(const std::string& s) {
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

int do_main(int argc, char** argv) {
  log::set_process_name("summarize_runs");
  std::vector<std::string> dirs;
  std::string csv, png;
  CLI::App app{"Summarize run folders (summary.json): successes, errors and times per object"};
  app.add_option("dirs", dirs, "run folders, each holding the summary.json launch.sh wrote")->required();
  app.add_option("--csv", csv, "also write one row per run to this CSV file");
  app.add_option("--png", png, "also plot every run's final error per object to this PNG file");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  std::vector<controller::RunRecord> runs;
  int readable = 0;
  for (const std::string& d : dirs) {
    runs.push_back(controller::read_run(d));
    const controller::RunRecord& r = runs.back();
    if (r.readable) ++readable;
    if (!r.readable) {
      std::printf("%s: unreadable: %s\n", r.dir.c_str(), r.reason.c_str());
    } else {
      char err[32] = "n/a";
      if (r.final_err_deg >= 0.0) std::snprintf(err, sizeof err, "%.2f", r.final_err_deg);
      std::printf("%s: %s goal %s: %s, final error %s deg (%s)\n", r.dir.c_str(), r.object.c_str(),
                  r.goal.empty() ? "?" : r.goal.c_str(), r.success ? "success" : "failed", err, r.reason.c_str());
    }
  }
  bool write_failed = false;
  if (!csv.empty()) {
    std::ofstream f(csv);
    if (!f) {
      FG_LOG_ERROR("cannot write %s (the table is printed all the same)", csv.c_str());
      write_failed = true;
    } else {
      f << "dir,object,goal,readable,success,final_err_deg,plan_time_s,total_time_s,drops,reason\n";
      for (const auto& r : runs) {
        f << csv_field(r.dir) << ',' << csv_field(r.object) << ',' << csv_field(r.goal) << ',' << r.readable << ','
          << r.success << ',' << r.final_err_deg << ',' << r.plan_time_s << ',' << r.total_time_s << ',' << r.drops
          << ',' << csv_field(r.reason) << '\n';
      }
    }
  }
  const auto figures = controller::summarize_runs(runs);
  if (!png.empty()) {
    const std::string title = std::to_string(runs.size()) + " runs: the final orientation error of each, per object";
    if (!controller::plot_runs(runs, png, title)) {
      FG_LOG_ERROR("cannot write %s (the table is printed all the same)", png.c_str());
      write_failed = true;
    }
  }
  std::printf("\n%s", controller::format_run_table(figures).c_str());
  std::printf("%s\n", controller::run_table_last_line(figures.back()).c_str());
  if (readable == 0) {
    FG_LOG_ERROR("none of the %zu folders holds a readable summary.json", dirs.size());
    return 3;
  }
  return write_failed ? 2 : 0;
}

}  // namespace

int main(int argc, char** argv) { return fg::guarded_main("summarize_runs", do_main, argc, argv, 3); }
