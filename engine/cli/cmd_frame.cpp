// `twin frame SCENE --t T --out frame.png`: simulates to T and writes that camera
// frame with the detection drawn (overlay.h).
#include <cmath>
#include <iostream>
#include <memory>

#include "engine/cli/cli.h"
#include "engine/outputs/atomic_file.h"
#include "engine/outputs/overlay.h"
#include "vision/render/png_file.h"

namespace twin::cli {
namespace {

void WriteFrame(const SceneArgs& args, double t_s, const std::string& out) {
  const engine::Scene probe = engine::LoadScene(args.file, args.overrides);
  RequireCartPendulum(probe, "`twin frame`");
  const double period_s = probe.design.sampling.period_s;
  const long long k = std::llround(t_s / period_s);
  std::vector<std::string> overrides = args.overrides;
  overrides.push_back("simulation.duration_s=" + std::to_string((k + 1) * period_s));
  const engine::Scene scene = engine::LoadScene(args.file, overrides);
  cv::Mat image;
  engine::RunOptions options;
  options.controller = scene.simulation.controller;
  options.frame_sink = [&](const engine::FrameView& f) {
    if (f.k == k) image = engine::DrawOverlay(f, "twin frame: " + options.controller);
  };
  const engine::RunResult r = engine::RunClosedLoop(scene, options);
  if (image.empty()) {
    throw engine::OutputError("the run ended (" + std::string(engine::ToString(r.status)) +
                              " at t = " + std::to_string(r.end_time_s) +
                              " s) before the frame at t = " + std::to_string(k * period_s) + " s");
  }
  const std::vector<unsigned char> png = vision::EncodePng(image);
  engine::WriteFileAtomically(out, std::string(png.begin(), png.end()));
  std::cout << "wrote " << out << " (t = " << k * period_s << " s, status " << engine::ToString(r.status) << ")\n";
}

}  // namespace

Command AddFrame(CLI::App& app) {
  struct Args : SceneArgs {
    double t_s = 1.0;
    std::string out = "frame.png";
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd =
      app.add_subcommand("frame", "Simulate to time t and write that camera frame with the detection drawn");
  AddSceneArgs(cmd, args.get());
  cmd->add_option("--t", args->t_s, "Time of the frame, s (rounded to a sampling instant)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--out", args->out, "PNG file")->capture_default_str();
  return {cmd, [args] { WriteFrame(*args, args->t_s, args->out); }};
}

}  // namespace twin::cli
