#include "fg/controller/run_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "fg/controller/scoring.hpp"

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

namespace fg::controller {

namespace {
// imwrite returns false for a folder that is not there, and throws for a name it cannot encode to.
bool write_png(const std::string& path, const cv::Mat& img) {
  try {
    return cv::imwrite(path, img);
  } catch (const cv::Exception&) {
    return false;
  }
}
}  // namespace

bool plot_runs(const std::vector<RunRecord>& runs, const std::string& png_path, const std::string& title,
               double success_deg) {
  std::vector<std::string> objects;
  for (const RunRecord& r : runs) {
    if (std::find(objects.begin(), objects.end(), r.object) == objects.end()) objects.push_back(r.object);
  }
  const int W = 1000, H = 640, left = 80, right = 30, top = 80, bottom = 80;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(img, title, {left, 36}, cv::FONT_HERSHEY_SIMPLEX, 0.75, {0, 0, 0}, 2, cv::LINE_AA);
  if (objects.empty()) {
    cv::putText(img, "no runs", {left, 120}, cv::FONT_HERSHEY_SIMPLEX, 0.8, {0, 0, 200}, 2);
    return write_png(png_path, img);
  }
  // The scale shows the errors that matter (up to four times the limit); larger ones sit at the top.
  double hi = 2.0 * success_deg;
  for (const RunRecord& r : runs) {
    if (r.readable && r.final_err_deg >= 0.0) hi = std::max(hi, std::min(r.final_err_deg * 1.1, 4.0 * success_deg));
  }
  const int x0 = left, x1 = W - right, y0 = top, y1 = H - bottom;
  auto Y = [&](double v) { return y1 - static_cast<int>((y1 - y0) * std::min(v, hi) / hi); };
  cv::rectangle(img, {x0, y0}, {x1, y1}, {0, 0, 0}, 1);
  int dec = 0;
  for (const double v : nice_ticks(0.0, hi, 6, &dec)) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.*f", dec, v);
    cv::line(img, {x0, Y(v)}, {x1, Y(v)}, {225, 225, 225}, 1);
    cv::putText(img, buf, {x0 - 45, Y(v) + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0}, 1, cv::LINE_AA);
  }
  cv::putText(img, "final error, deg", {8, y0 - 12}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0}, 1, cv::LINE_AA);
  cv::line(img, {x0, Y(success_deg)}, {x1, Y(success_deg)}, {0, 140, 255}, 2);
  cv::putText(img, "success limit", {x1 - 120, Y(success_deg) - 6}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 110, 220}, 1,
              cv::LINE_AA);
  const double col_w = static_cast<double>(x1 - x0) / static_cast<double>(objects.size());
  for (size_t c = 0; c < objects.size(); ++c) {
    const int cx = x0 + static_cast<int>(col_w * (static_cast<double>(c) + 0.5));
    int n = 0, k = 0;
    for (const RunRecord& r : runs) n += r.object == objects[c] ? 1 : 0;
    for (const RunRecord& r : runs) {
      if (r.object != objects[c]) continue;
      // Spread the dots of a column across its middle half, in run order.
      const int x = n > 1 ? cx + static_cast<int>(col_w * 0.5 * (static_cast<double>(k) / (n - 1) - 0.5)) : cx;
      ++k;
      const bool known = r.readable && r.final_err_deg >= 0.0;
      const cv::Scalar colour = r.success ? cv::Scalar(60, 170, 60) : cv::Scalar(40, 40, 210);
      if (!known || r.final_err_deg > hi) {
        const int y = y0 + 10;
        cv::line(img, {x - 6, y - 6}, {x + 6, y + 6}, colour, 2, cv::LINE_AA);
        cv::line(img, {x - 6, y + 6}, {x + 6, y - 6}, colour, 2, cv::LINE_AA);
        if (known) {
          char buf[32];
          std::snprintf(buf, sizeof buf, "%.0f", r.final_err_deg);
          cv::putText(img, buf, {x - 10, y + 24}, cv::FONT_HERSHEY_SIMPLEX, 0.4, colour, 1, cv::LINE_AA);
        }
      } else {
        cv::circle(img, {x, Y(r.final_err_deg)}, 6, colour, cv::FILLED, cv::LINE_AA);
      }
    }
    int s = 0;
    for (const RunRecord& r : runs) s += r.object == objects[c] && r.success ? 1 : 0;
    const std::string label = objects[c] + " " + std::to_string(s) + "/" + std::to_string(n);
    int base = 0;
    const cv::Size ts = cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, 0.6, 1, &base);
    cv::putText(img, label, {cx - ts.width / 2, y1 + 30}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {0, 0, 0}, 1, cv::LINE_AA);
  }
  cv::putText(img, "green: success, red: failure; a cross at the top: off the scale (its error written) or not known",
              {x0, H - 18}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {80, 80, 80}, 1, cv::LINE_AA);
  return write_png(png_path, img);
}

}  // namespace fg::controller
