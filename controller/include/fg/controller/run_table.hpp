// The figures of several runs at once, read from their summary.json files: per object, how many succeeded,
// the final orientation error, the planning and the total time (the paper's Fig. 11 table), and any drop.
// Used by build/bin/summarize_runs and scripts/fig11.sh; a run whose summary cannot be read counts as a
// failure, with why.
#pragma once

#include <string>
#include <vector>

namespace fg::controller {

struct RunRecord {
  std::string dir;                // the run folder
  bool readable = false;          // its summary.json was read and had the figures below
  std::string object = "?";
  std::string goal;               // the summary's goal (a face, a sequence or w,x,y,z)
  bool success = false;
  double final_err_deg = -1.0;    // < 0: not known
  double plan_time_s = 0.0;
  double total_time_s = 0.0;
  long drops = 0;
  std::string reason;             // the summary's reason, or why it could not be read
};

// Reads DIR/summary.json. Never throws: a missing, malformed or incomplete summary gives readable = false
// and the reason says what was wrong.
RunRecord read_run(const std::string& dir);

struct ObjectFigures {
  std::string object;
  int runs = 0, successes = 0, unreadable = 0;
  long drops = 0;
  // Means over the successful runs (the paper's Fig. 11 reports the successful executions); NaN when
  // none succeeded.
  double err_deg = 0.0, err_max_deg = 0.0, plan_s = 0.0, total_s = 0.0;
  double err_all_deg = 0.0;       // mean final error over every run whose error is known (NaN if none)
};

// Per object, in the order the objects first appear; the last entry is every run together, named "all".
std::vector<ObjectFigures> summarize_runs(const std::vector<RunRecord>& runs);

// The table as text: one row per object and one for all runs.
std::string format_run_table(const std::vector<ObjectFigures>& figures);

// The last line tools read: runs= success= drops= unreadable= mean_err_deg= max_err_deg= mean_plan_s=
// mean_total_s= (over all runs; NaN figures print as nan).
std::string run_table_last_line(const ObjectFigures& all);

// A PNG of every run's final error, one column per object (in the order they first appear): a dot per run,
// green for a success, red for a failure (a cross at the top for one whose error is not known or is off
// the scale), the success limit as a line. Returns false if it could not write.
bool plot_runs(const std::vector<RunRecord>& runs, const std::string& png_path, const std::string& title,
               double success_deg = 5.0);

}  // namespace fg::controller
