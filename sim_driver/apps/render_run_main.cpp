// render_run: pictures of the hand in motion from a run's LCM log. Reads SIM_TRUTH (the simulator's
// record of every hand geom and the object), shows a sample every --every-s seconds of stack time in the
// object's scene and renders it offscreen from a fixed camera, MuJoCo's own renderer. Writes
// hand_NNNN.png and hand_sheet.png; the last line is `frames=N skipped=M out=DIR`.
// Needs an OpenGL context: Mesa's EGL works headless; else run under `xvfb-run -a`.
// Exit codes: 0 frames written, 1 nothing to render or a render failure, 2 bad flags, 3 the log or the
// scene cannot be opened.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "fg/common/main_guard.hpp"
#include "fg/common/channels.hpp"
#include "fg/common/health.hpp"
#include "fg/common/log_event.hpp"
#include "fg/sim/contact_sheet.hpp"
#include "fg/sim/hand_sim.hpp"
#include "fg/sim/offscreen_renderer.hpp"
#include "fg/sim/truth_replay.hpp"

namespace {

namespace fs = std::filesystem;

int do_main(int argc, char** argv) {
  CLI::App app{"Renders the hand in motion from a run's LCM log (SIM_TRUTH)"};
  std::string log_path, out_dir, models_dir, camera = "fixed";
  double every_s = 2.0;
  int width = 640, height = 480, max_frames = 60;
  app.add_option("--log", log_path, "the run's LCM log (run.lcmlog)")->required();
  app.add_option("--out", out_dir, "directory for hand_NNNN.png and hand_sheet.png")->required();
  app.add_option("--every-s", every_s, "stack time between frames, s")->check(CLI::Range(0.01, 600.0));
  app.add_option("--max-frames", max_frames, "at most this many frames")->check(CLI::Range(1, 10000));
  app.add_option("--models-dir", models_dir, "models directory (default: the build tree's)");
  app.add_option("--camera", camera, "scene camera name (fixed, below) or '' for a free view");
  app.add_option("--width", width, "image width, px")->check(CLI::Range(64, 1280));
  app.add_option("--height", height, "image height, px")->check(CLI::Range(48, 960));
  CLI11_PARSE(app, argc, argv);
  if (models_dir.empty()) models_dir = fg::sim::default_models_dir();

  lcm::LogFile log(log_path, "r");
  if (!log.good()) {
    std::fprintf(stderr, "render_run: cannot read LCM log '%s'\n", log_path.c_str());
    return 3;
  }
  std::unique_ptr<fg::sim::TruthReplay> replay;
  std::unique_ptr<fg::sim::OffscreenRenderer> renderer;
  std::vector<cv::Mat> frames;
  int64_t next_utime = 0, first_utime = -1;
  int skipped = 0;
  try {
    fs::create_directories(out_dir);
    for (const lcm::LogEvent* e = log.readNextEvent(); e != nullptr; e = log.readNextEvent()) {
      if (e->channel != fg::channels::kSimTruth) continue;
      fglcm::sim_truth_t t;
      if (!fg::decode_exact(*e, &t)) {
        ++skipped;  // malformed or of another type: counted, not fatal
        continue;
      }
      if (first_utime < 0) first_utime = t.utime;
      if (t.utime < next_utime) continue;
      if (!replay) {
        const std::string object = fg::get_text(t.object_name);
        if (!fg::sim::is_object_name(object)) {
          ++skipped;
          continue;
        }
        replay = std::make_unique<fg::sim::TruthReplay>(models_dir, object);
        renderer = std::make_unique<fg::sim::OffscreenRenderer>(replay->model(), width, height);
      }
      try {
        replay->show(t);
      } catch (const fg::sim::ReplayError& err) {
        std::fprintf(stderr, "render_run: sample at %.3f s skipped: %s\n", t.utime * 1e-6, err.what());
        ++skipped;
        continue;
      }
      const auto rgb = renderer->render(replay->data(), camera);
      cv::Mat img(renderer->height(), renderer->width(), CV_8UC3, const_cast<uint8_t*>(rgb.data()));
      cv::Mat bgr;
      cv::cvtColor(img, bgr, cv::COLOR_RGB2BGR);
      char label[96];
      std::snprintf(label, sizeof(label), "%s t=%.1fs%s", fg::get_text(t.object_name).c_str(),
                    (t.utime - first_utime) * 1e-6, t.object_dropped ? " DROPPED" : "");
      cv::putText(bgr, label, {10, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {235, 235, 235}, 2, cv::LINE_AA);
      char name[64];
      std::snprintf(name, sizeof(name), "hand_%04zu.png", frames.size());
      if (!cv::imwrite((fs::path(out_dir) / name).string(), bgr)) {
        std::fprintf(stderr, "render_run: cannot write %s in %s\n", name, out_dir.c_str());
        return 1;
      }
      frames.push_back(bgr);
      next_utime = t.utime + static_cast<int64_t>(every_s * 1e6);
      if (static_cast<int>(frames.size()) >= max_frames) break;
    }
  } catch (const fg::sim::ReplayError& e) {
    std::fprintf(stderr, "render_run: %s\n", e.what());
    return 3;
  } catch (const fg::sim::RenderError& e) {
    std::fprintf(stderr, "render_run: %s\n", e.what());
    return 1;
  }
  if (frames.empty()) {
    std::fprintf(stderr, "render_run: no SIM_TRUTH sample to render in '%s'\n", log_path.c_str());
    return 1;
  }
  const cv::Mat sheet = fg::sim::contact_sheet(frames);
  cv::imwrite((fs::path(out_dir) / "hand_sheet.png").string(), sheet);
  std::printf("frames=%zu skipped=%d out=%s\n", frames.size(), skipped, out_dir.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return fg::guarded_main("render_run", do_main, argc, argv, 1); }
