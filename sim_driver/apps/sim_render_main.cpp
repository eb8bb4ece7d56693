// sim_render: runs a scripted grasp of one object in the simulated Model Q and writes rendered frames
// (PNG) from a fixed camera, offscreen, so a user can see what happened. Optional: a contact sheet of
// the frames. Needs an OpenGL context: Mesa's EGL works headless here; else run under `xvfb-run -a`.
// Exit codes: 0 frames written, 1 simulation/render failure, 2 bad flags.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "fg/common/main_guard.hpp"
#include "fg/sim/contact_sheet.hpp"
#include "fg/sim/grasp.hpp"
#include "fg/sim/hand_sim.hpp"
#include "fg/sim/offscreen_renderer.hpp"

namespace {

namespace fs = std::filesystem;

int do_main(int argc, char** argv) {
  CLI::App app{"Renders PNG frames of a scripted grasp in the simulated Model Q"};
  fg::sim::SimConfig config;
  std::string out_dir, camera = "fixed", hold = "rotary";
  double duration = 6.0, fps = 10.0;
  int width = 640, height = 480;
  app.add_option("--object", config.object, "object: cube, sphere, truck, duck, bunny")->required();
  app.add_option("--out", out_dir, "directory for frame_NNNN.png and sheet.png")->required();
  app.add_option("--models-dir", config.models_dir, "models directory (default: the build tree's)");
  app.add_option("--camera", camera, "scene camera name (fixed, below) or '' for a free view");
  app.add_option("--hold", hold, "final holding pair: rotary (fingers 1-2) or push (fingers 3-4)")
      ->check(CLI::IsMember({"rotary", "push"}));
  app.add_option("--duration", duration, "simulated seconds to run, s")->check(CLI::Range(0.1, 120.0));
  app.add_option("--fps", fps, "frames per simulated second, Hz")->check(CLI::Range(0.5, 120.0));
  app.add_option("--width", width, "image width, px")->check(CLI::Range(64, 1280));
  app.add_option("--height", height, "image height, px")->check(CLI::Range(48, 960));
  CLI11_PARSE(app, argc, argv);

  try {
    fg::sim::HandSim sim(config);
    fg::sim::OffscreenRenderer renderer(sim.model(), width, height);
    fs::create_directories(out_dir);
    const fg::sim::ScriptedGrasp script(fg::sim::grasp_params(config.object),
                                        hold == "rotary" ? fg::sim::HoldPair::kRotaryPair
                                                         : fg::sim::HoldPair::kPushPair);
    sim.schedule_pedestal_retraction(script.pedestal_delay());
    std::vector<cv::Mat> frames;
    int index = 0;
    double next_frame = 0.0;
    while (sim.time() <= duration + 1e-9) {
      if (sim.time() + 1e-9 >= next_frame) {
        const auto rgb = renderer.render(sim.data(), camera);
        cv::Mat img(renderer.height(), renderer.width(), CV_8UC3, const_cast<uint8_t*>(rgb.data()));
        cv::Mat bgr;
        cv::cvtColor(img, bgr, cv::COLOR_RGB2BGR);
        char label[96];
        std::snprintf(label, sizeof(label), "%s t=%.2fs%s", config.object.c_str(), sim.time(),
                      sim.dropped() ? " DROPPED" : "");
        cv::putText(bgr, label, {10, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {235, 235, 235}, 2, cv::LINE_AA);
        char name[64];
        std::snprintf(name, sizeof(name), "frame_%04d.png", index++);
        if (!cv::imwrite((fs::path(out_dir) / name).string(), bgr)) {
          std::fprintf(stderr, "sim_render: cannot write %s\n", name);
          return 1;
        }
        frames.push_back(bgr);
        next_frame += 1.0 / fps;
      }
      sim.set_goals(script.goals_at(sim.time()));
      sim.step(1);
    }
    // Contact sheet: up to 12 frames evenly spread, 4 per row, half size.
    const cv::Mat sheet = fg::sim::contact_sheet(frames);
    if (!sheet.empty()) cv::imwrite((fs::path(out_dir) / "sheet.png").string(), sheet);
    const auto o = sim.object_state();
    std::printf("frames=%d out=%s object_z_mm=%.1f dropped=%d\n", index, out_dir.c_str(), o.pose.position[2] * 1e3,
                o.dropped ? 1 : 0);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sim_render: %s\n", e.what());
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) { return fg::guarded_main("sim_render", do_main, argc, argv, 1); }
