// Scores a finished (or failed, or interrupted) run from its LCM log against simulator truth and writes
// <out>/summary.json, <out>/trajectory.csv and <out>/trajectory.png. ./launch.sh runs it after every run.
//
//   score_run --log DIR/run.lcmlog --out DIR [--result DIR/controller_result.json]
// (the result defaults to the one beside the log, and task flags not given to the task it records)
//             [--goal B | --sequence F,A,B] [--position x,y,z | --translate 0,dy,dz] [--object cube] [--start A]
//             [--exited NAME:CODE:TEXT ...] [--stopped-by TEXT]   (launch.sh: processes that exited, its time limit)
//
// Exit codes: 0 success (goal reached within --success-deg, no drop), 1 not a success (the summary is
// still written), 2 bad flags, 3 the log cannot be read.
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "fg/common/main_guard.hpp"
#include "fg/common/log.hpp"
#include "fg/controller/object_control.hpp"
#include "fg/controller/scoring.hpp"

namespace {
using namespace fg;

int do_main(int argc, char** argv) {
  log::set_process_name("score_run");
  std::string log_path, out, result_path, goal = "B", sequence, position, translate, object = "cube", start = "A";
  double success_deg = 5.0, sequence_deg = 8.0;
  CLI::App app{"Score a run from its LCM log (simulator truth)"};
  app.add_option("--log", log_path, "the run's LCM log")->required();
  app.add_option("--out", out, "output folder")->required();
  app.add_option("--result", result_path, "the controller's controller_result.json (default: the one beside the log)");
  app.add_option("--goal", goal, "goal face A-F or w,x,y,z");
  app.add_option("--sequence", sequence, "face sequence (overrides --goal)");
  app.add_option("--position", position, "goal position x,y,z, m");
  app.add_option("--translate", translate, "0,dy,dz, m: the task's translation from where the grasp left the object");
  app.add_option("--object", object, "object name");
  app.add_option("--start", start, "start face or w,x,y,z");
  app.add_option("--success-deg", success_deg, "largest final error of a success, deg");
  app.add_option("--sequence-deg", sequence_deg, "largest error at each goal of a sequence, deg");
  std::string stopped_by;
  app.add_option("--stopped-by", stopped_by,
                 "why the launcher stopped the run before the controller finished (its --duration limit): named in "
                 "the reason of a failure");
  std::vector<std::string> exited;
  app.add_option("--exited", exited,
                 "NAME:CODE:TEXT of a process that exited while the controller ran (launch.sh passes them): "
                 "recorded in the summary and named in the reason of a failure");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  // The controller's result: --result, else the one beside the log (a run folder holds both). Task flags
  // not given default to the task it records, so a run folder is rescored as it was run.
  if (result_path.empty()) {
    const auto beside = std::filesystem::path(log_path).parent_path() / "controller_result.json";
    if (std::filesystem::exists(beside)) result_path = beside.string();
  }
  nlohmann::json result = nlohmann::json::object();
  if (!result_path.empty()) {
    std::ifstream f(result_path);
    if (f) {
      try {
        f >> result;
      } catch (const std::exception& e) {
        FG_LOG_WARN("cannot parse %s: %s", result_path.c_str(), e.what());
      }
    } else {
      FG_LOG_WARN("no controller result at %s (the controller did not finish)", result_path.c_str());
    }
  }
  if (!result.is_object()) result = nlohmann::json::object();
  const auto recorded = [](const nlohmann::json& from, const char* key) {
    return from.is_object() && from.contains(key) && from[key].is_string() ? from[key].get<std::string>()
                                                                           : std::string();
  };
  if (app.count("--object") == 0 && !recorded(result, "object").empty()) object = recorded(result, "object");
  if (app.count("--start") == 0 && !recorded(result, "start").empty()) start = recorded(result, "start");
  const bool task_given =
      app.count("--goal") + app.count("--sequence") + app.count("--position") + app.count("--translate") > 0;
  if (!task_given && result.contains("task")) {
    const nlohmann::json& task = result["task"];
    if (!recorded(task, "goal").empty()) goal = recorded(task, "goal");
    sequence = recorded(task, "sequence");
    position = recorded(task, "position");
    translate = recorded(task, "translate");
  } else if (!task_given && !recorded(result, "goal").empty()) {
    // A result written before it recorded "task": its "goal" is the goal or the face sequence.
    const std::string g = recorded(result, "goal");
    const bool faces = g.find(',') != std::string::npos && g.find_first_not_of("ABCDEF,") == std::string::npos;
    (faces ? sequence : goal) = g;
    FG_LOG_WARN("%s records no task: rescored against its goal %s (a translation, if any, is not known)",
                result_path.c_str(), g.c_str());
  }
  // What only the launcher knew (processes that exited, its time limit) is in the summary it had scored
  // beside the log: a rescore without those flags keeps it, so it gives the same reason.
  {
    const auto beside = std::filesystem::path(log_path).parent_path() / "summary.json";
    std::ifstream f(beside);
    nlohmann::json previous;
    bool read = false;
    if (f) {
      try {
        f >> previous;
        read = previous.is_object();
      } catch (const std::exception& e) {
        FG_LOG_WARN("cannot parse %s (the launcher's record in it is not kept): %s", beside.string().c_str(), e.what());
      }
    }
    if (read && app.count("--stopped-by") == 0) stopped_by = recorded(previous, "stopped_by");
    if (read && app.count("--exited") == 0 && previous.contains("process_exits") && previous["process_exits"].is_array()) {
      for (const auto& e : previous["process_exits"]) {
        if (!e.is_object()) continue;
        exited.push_back(recorded(e, "process") + ":" + recorded(e, "code") + ":" + recorded(e, "error"));
      }
    }
  }
  std::vector<controller::Goal> goals;
  try {
    goals = sequence.empty() ? std::vector<controller::Goal>{controller::parse_orientation_goal(goal)}
                             : controller::parse_face_sequence(sequence);
    if (!position.empty()) goals.back().position = controller::parse_position(position);
    if (!translate.empty()) {
      if (!position.empty()) throw std::invalid_argument("--position and --translate exclude each other");
      goals.back().offset = controller::parse_translation(translate);
    }
  } catch (const std::exception& e) {
    FG_LOG_ERROR("%s", e.what());
    return 2;
  }
  controller::Score s;
  try {
    s = controller::score_log(log_path, goals);
  } catch (const std::exception& e) {
    FG_LOG_ERROR("%s", e.what());
    return 3;
  }
  const bool controller_done = result.value("success", false);
  bool all_goals = true;
  for (const auto& g : s.goals) all_goals = all_goals && g.reached && g.err_deg <= (goals.size() > 1 ? sequence_deg : success_deg);
  const bool success = controller_done && !s.dropped && s.final_err_deg >= 0 && s.final_err_deg <= success_deg && all_goals;
  nlohmann::json j;
  j["object"] = object;
  j["start"] = start;
  j["goal"] = sequence.empty() ? goal : sequence;
  j["success"] = success;
  j["final_err_deg"] = s.final_err_deg;
  j["final_pos_err_mm"] = s.final_pos_err_mm;
  j["tracker_err_deg"] = s.tracker_err_deg;
  j["tracker_err_mm"] = s.tracker_err_mm;
  j["total_time_s"] = s.total_time_s;
  j["wall_time_s"] = s.wall_time_s;
  j["realtime_factor"] = s.realtime_factor;
  j["plan_time_s"] = result.value("plan_time_s", 0.0);
  j["n_actions"] = s.n_actions;
  j["n_regrasps"] = s.n_regrasps;
  j["n_recoveries"] = s.n_recoveries;
  j["drops"] = s.dropped ? 1 : 0;
  j["overruns"] = s.overruns;
  j["holds"] = s.holds;
  j["hold_time_s"] = s.hold_time_s;
  std::string reason = result.value("reason", std::string("the controller wrote no result (killed or never started)"));
  if (controller_done && !success) {
    reason = s.dropped ? "dropped" : "final error " + std::to_string(s.final_err_deg) + " deg above the limit";
    if (!s.dropped && s.final_err_deg >= 0 && s.final_err_deg <= success_deg) {
      // The last goal is fine: name the goal on the way that was passed too far off.
      const double limit = goals.size() > 1 ? sequence_deg : success_deg;
      for (size_t i = 0; i < s.goals.size(); ++i) {
        const auto& g = s.goals[i];
        if (g.reached && g.err_deg <= limit) continue;
        char buf[160];
        std::snprintf(buf, sizeof(buf), "goal %s (%zu of %zu) %s %.1f deg off (limit %.1f deg)", g.label.c_str(), i + 1,
                      s.goals.size(), g.reached ? "reached" : "not reached,", g.err_deg, limit);
        reason = buf;
        break;
      }
    }
  }
  // Processes that exited during the run, with their first error: a driver that could not open its port
  // otherwise shows only as the controller's "no motor status from the driver".
  j["process_exits"] = nlohmann::json::array();
  for (const std::string& e : exited) {
    const auto a = e.find(':');
    const auto b = a == std::string::npos ? a : e.find(':', a + 1);
    const std::string name = e.substr(0, a);
    const std::string code = a == std::string::npos ? "" : e.substr(a + 1, b == std::string::npos ? b : b - a - 1);
    const std::string text = b == std::string::npos ? "" : e.substr(b + 1);
    j["process_exits"].push_back({{"process", name}, {"code", code}, {"error", text}});
    if (!success) {
      reason += "; " + name + " exited" + (code.empty() ? "" : " with code " + code) + (text.empty() ? "" : ": " + text);
    }
  }
  if (!success && !stopped_by.empty()) reason += "; the launcher stopped the run: " + stopped_by;
  if (!stopped_by.empty()) j["stopped_by"] = stopped_by;
  j["reason"] = reason;
  j["goals"] = nlohmann::json::array();
  for (const auto& g : s.goals) {
    j["goals"].push_back({{"goal", g.label}, {"reached", g.reached}, {"t_s", g.reached_t}, {"err_deg", g.err_deg}});
  }
  j["samples"] = {{"truth", s.n_truth}, {"poses", s.n_poses}, {"controller_status", s.n_status}};
  if (result.contains("seed")) j["seed"] = result["seed"];
  std::filesystem::create_directories(out);
  {
    std::ofstream f(out + "/summary.json");
    f << j.dump(2) << "\n";
  }
  controller::write_trajectory_csv(s, out + "/trajectory.csv");
  char title[256];
  std::snprintf(title, sizeof title, "%s %s -> %s: %s, final error %.1f deg", object.c_str(), start.c_str(),
                (sequence.empty() ? goal : sequence).c_str(), success ? "success" : "FAILED", s.final_err_deg);
  controller::plot_trajectory(s, out + "/trajectory.png", title);
  std::printf("success=%d final_err_deg=%.2f final_pos_err_mm=%.2f tracker_err_deg=%.2f total_time_s=%.1f "
              "n_actions=%lld n_regrasps=%lld drops=%d rtf=%.2f\n",
              success ? 1 : 0, s.final_err_deg, s.final_pos_err_mm, s.tracker_err_deg, s.total_time_s,
              static_cast<long long>(s.n_actions), static_cast<long long>(s.n_regrasps), s.dropped ? 1 : 0, s.realtime_factor);
  return success ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) { return fg::guarded_main("score_run", do_main, argc, argv, 1); }
