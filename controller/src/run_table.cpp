#include "fg/controller/run_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>

#include <nlohmann/json.hpp>

namespace fg::controller {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool finite_number(const nlohmann::json& j, const char* key) {
  return j.contains(key) && j[key].is_number() && std::isfinite(j[key].get<double>());
}

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

}  // namespace

RunRecord read_run(const std::string& dir) {
  RunRecord r;
  r.dir = dir;
  const std::filesystem::path path = std::filesystem::path(dir) / "summary.json";
  std::ifstream f(path);
  if (!f) {
    r.reason = "no summary.json (" + path.string() + ")";
    return r;
  }
  nlohmann::json j;
  try {
    f >> j;
  } catch (const std::exception& e) {
    r.reason = "summary.json cannot be parsed: " + std::string(e.what());
    return r;
  }
  if (!j.is_object()) {
    r.reason = "summary.json is not a JSON object";
    return r;
  }
  if (j.contains("object") && j["object"].is_string()) r.object = j["object"].get<std::string>();
  if (j.contains("goal") && j["goal"].is_string()) r.goal = j["goal"].get<std::string>();
  if (j.contains("reason") && j["reason"].is_string()) r.reason = j["reason"].get<std::string>();
  if (!j.contains("success") || !j["success"].is_boolean()) {
    r.reason = "summary.json has no success verdict" + (r.reason.empty() ? std::string() : " (" + r.reason + ")");
    return r;
  }
  r.readable = true;
  r.success = j["success"].get<bool>();
  // A refused task's summary has no figures beyond its verdict and reason: they stay "not known".
  if (finite_number(j, "final_err_deg")) r.final_err_deg = j["final_err_deg"].get<double>();
  if (finite_number(j, "plan_time_s")) r.plan_time_s = j["plan_time_s"].get<double>();
  if (finite_number(j, "total_time_s")) r.total_time_s = j["total_time_s"].get<double>();
  if (j.contains("drops") && j["drops"].is_number_integer()) r.drops = j["drops"].get<long>();
  if (r.success && r.final_err_deg < 0.0) {
    // A success without its error cannot be weighed: not counted as one.
    r.success = false;
    r.reason = "summary.json says success but has no final_err_deg";
  }
  return r;
}

std::vector<ObjectFigures> summarize_runs(const std::vector<RunRecord>& runs) {
  std::vector<std::string> order;
  for (const RunRecord& r : runs) {
    if (std::find(order.begin(), order.end(), r.object) == order.end()) order.push_back(r.object);
  }
  order.push_back("all");
  std::vector<ObjectFigures> out;
  for (const std::string& name : order) {
    ObjectFigures g;
    g.object = name;
    double err = 0.0, err_max = 0.0, plan = 0.0, total = 0.0, err_all = 0.0;
    int known = 0;
    for (const RunRecord& r : runs) {
      if (name != "all" && r.object != name) continue;
      ++g.runs;
      if (!r.readable) ++g.unreadable;
      g.drops += r.drops;
      if (r.readable && r.final_err_deg >= 0.0) {
        err_all += r.final_err_deg;
        ++known;
      }
      if (!r.success) continue;
      ++g.successes;
      err += r.final_err_deg;
      err_max = std::max(err_max, r.final_err_deg);
      plan += r.plan_time_s;
      total += r.total_time_s;
    }
    const double n = g.successes;
    g.err_deg = n > 0 ? err / n : kNaN;
    g.err_max_deg = n > 0 ? err_max : kNaN;
    g.plan_s = n > 0 ? plan / n : kNaN;
    g.total_s = n > 0 ? total / n : kNaN;
    g.err_all_deg = known > 0 ? err_all / known : kNaN;
    out.push_back(g);
  }
  return out;
}

std::string format_run_table(const std::vector<ObjectFigures>& figures) {
  char line[256];
  std::string s;
  std::snprintf(line, sizeof line, "%-8s %9s %6s %12s %12s %12s %12s %11s\n", "object", "successes", "drops",
                "err_deg", "err_max_deg", "plan_time_s", "total_time_s", "err_all_deg");
  s += line;
  for (const ObjectFigures& g : figures) {
    const std::string k = std::to_string(g.successes) + "/" + std::to_string(g.runs);
    std::snprintf(line, sizeof line, "%-8s %9s %6ld %12s %12s %12s %12s %11s\n", g.object.c_str(), k.c_str(), g.drops,
                  fixed(g.err_deg, 2).c_str(), fixed(g.err_max_deg, 2).c_str(), fixed(g.plan_s, 4).c_str(),
                  fixed(g.total_s, 1).c_str(), fixed(g.err_all_deg, 2).c_str());
    s += line;
  }
  s += "(err, plan and total time: means over the successful runs, as the paper's Fig. 11; err_all_deg: over "
       "every run with a known error)\n";
  return s;
}

std::string run_table_last_line(const ObjectFigures& all) {
  return "runs=" + std::to_string(all.runs) + " success=" + std::to_string(all.successes) +
         " drops=" + std::to_string(all.drops) + " unreadable=" + std::to_string(all.unreadable) +
         " mean_err_deg=" + fixed(all.err_deg, 2) + " max_err_deg=" + fixed(all.err_max_deg, 2) +
         " mean_plan_s=" + fixed(all.plan_s, 4) + " mean_total_s=" + fixed(all.total_s, 1);
}

}  // namespace fg::controller
