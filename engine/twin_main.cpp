// The `twin` command line: validate, design, network, run, frame, bench, merge. Every
// subcommand but merge takes a scene and `--set key.path=value` overrides. Exit codes:
// 0 done, 2 a user's mistake (bad scene, option or path), with no output files
// written; 1 an internal failure.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "engine/atomic_file.h"
#include "engine/bench_output.h"
#include "engine/closed_loop.h"
#include "engine/design_report.h"
#include "engine/network_report.h"
#include "engine/overlay.h"
#include "engine/scene.h"
#include "engine/video_writer.h"
#include "network/trace_io.h"

namespace {

using twin::engine::Scene;

struct SceneArgs {
  std::string file;
  std::vector<std::string> overrides;
};

void AddSceneArgs(CLI::App* cmd, SceneArgs* args) {
  cmd->add_option("scene", args->file, "Scene file (YAML)")->required();
  cmd->add_option("--set", args->overrides, "Override a scene value: key.path=value (repeatable)")
      ->type_size(1)
      ->allow_extra_args(false);
}

// progress on a terminal only, so logs and pipes stay clean
void ShowProgress(double fraction) {
  static int last = -1;
  const int percent = static_cast<int>(fraction * 100);
  if (percent == last) return;
  last = percent;
  std::fprintf(stderr, "\r  %3d%%", percent);
  if (percent >= 100) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

void RunAndWrite(const Scene& scene, const std::string& out_dir, twin::engine::VideoOptions video) {
  twin::engine::RunOptions options;
  options.controller = scene.simulation.controller;
  if (::isatty(STDERR_FILENO)) options.progress = ShowProgress;
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw twin::engine::OutputError(out_dir + ": cannot create the output directory: " + ec.message());
  std::unique_ptr<twin::engine::VideoWriter> writer;
  if (!video.path.empty()) {
    if (scene.plant.kind != twin::engine::PlantConfig::Kind::kCartPendulum) {
      throw twin::engine::SceneError(scene.file + ": plant: a video films the cart-pendulum; this scene has an LTI plant");
    }
    video.label = std::string(twin::engine::ToString(options.controller)) + "  seed " + std::to_string(scene.simulation.seed);
    writer = std::make_unique<twin::engine::VideoWriter>(video, scene.design.sampling.period_s);
    options.frame_sink = [&](const twin::engine::FrameView& f) { writer->Add(f); };
  }
  const twin::engine::RunResult r = twin::engine::RunClosedLoop(scene, options);
  if (writer) {
    const std::string written = writer->Finish(std::string("status: ") + twin::engine::ToString(r.status));
    std::cout << "wrote " << written << " (" << writer->codec() << ")\n";
  }
  for (const auto& w : r.warnings) std::cerr << "warning: " << w << "\n";
  twin::engine::WriteFileAtomically(out_dir + "/samples.csv", twin::engine::SamplesCsv(scene, r));
  twin::engine::WriteFileAtomically(out_dir + "/summary.json", twin::engine::SummaryJson(scene, r, options.controller));
  if (!r.compute_trace.empty()) {
    // the compute times this run used, replayable with vision.compute_time={mode: replay, file: ...}
    std::ostringstream csv;
    twin::network::WriteTraceCsv(csv, {{twin::engine::kVisionCompute, &r.compute_trace}});
    twin::engine::WriteFileAtomically(out_dir + "/compute_times.csv", csv.str());
  }
  std::cout << "status " << twin::engine::ToString(r.status) << " at t = " << r.end_time_s << " s ("
            << twin::engine::ToString(options.controller) << ", seed " << scene.simulation.seed << "); max |θ| = "
            << r.metrics.max_abs_theta_rad << ", SCP = " << r.metrics.SCP_m << ", SPA = " << r.metrics.SPA_rad
            << "; " << r.simulated_s / std::max(r.wall_s, 1e-9) << "× real time\n"
            << "wrote " << out_dir << "/samples.csv and " << out_dir << "/summary.json\n";
  if (r.frames > 0) {
    std::cout << r.frames << " frames, " << r.frames_without_detection << " without a detection\n";
  }
}

void WriteFrame(const SceneArgs& args, double t_s, const std::string& out) {
  const Scene probe = twin::engine::LoadScene(args.file, args.overrides);
  if (probe.plant.kind != twin::engine::PlantConfig::Kind::kCartPendulum) {
    throw twin::engine::SceneError(args.file + ": plant: `twin frame` films the cart-pendulum; this scene has an LTI plant");
  }
  const double period_s = probe.design.sampling.period_s;
  const long long k = std::llround(t_s / period_s);
  std::vector<std::string> overrides = args.overrides;
  overrides.push_back("simulation.duration_s=" + std::to_string((k + 1) * period_s));
  const Scene scene = twin::engine::LoadScene(args.file, overrides);
  cv::Mat image;
  twin::engine::RunOptions options;
  options.controller = scene.simulation.controller;
  options.frame_sink = [&](const twin::engine::FrameView& f) {
    if (f.k == k) image = twin::engine::DrawOverlay(f, std::string("twin frame: ") + twin::engine::ToString(options.controller));
  };
  const twin::engine::RunResult r = twin::engine::RunClosedLoop(scene, options);
  if (image.empty()) {
    std::cerr << "error: the run ended (" << twin::engine::ToString(r.status) << " at t = " << r.end_time_s
              << " s) before the frame at t = " << k * period_s << " s\n";
    std::exit(2);
  }
  std::vector<unsigned char> png;
  cv::imencode(".png", image, png);
  twin::engine::WriteFileAtomically(out, std::string(png.begin(), png.end()));
  std::cout << "wrote " << out << " (t = " << k * period_s << " s, status " << twin::engine::ToString(r.status) << ")\n";
}

twin::engine::Shard ParseShard(const std::string& text) {
  twin::engine::Shard s;
  char slash = 0;
  std::istringstream in(text);
  if (!(in >> s.index >> slash >> s.count) || slash != '/' || !in.eof() || s.count < 1 || s.index < 0 || s.index >= s.count) {
    throw twin::engine::OutputError("--shard " + text + ": expected i/N with 0 ≤ i < N");
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"twin: digital twin of a networked visual-servo inverted pendulum"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "twin 0.1.0");

  SceneArgs validate_args;
  CLI::App* validate = app.add_subcommand("validate", "Check a scene and print the resolved configuration");
  AddSceneArgs(validate, &validate_args);

  SceneArgs design_args;
  bool design_json = false;
  CLI::App* design = app.add_subcommand("design", "Compute the controller, the LQR baseline and Theorem 1's bounds");
  AddSceneArgs(design, &design_args);
  design->add_flag("--json", design_json, "Print one JSON object instead of text");

  SceneArgs network_args;
  long long network_samples = 1000;
  std::string network_out;
  bool network_json = false;
  CLI::App* network = app.add_subcommand("network", "Exercise both network channels and summarize their delays");
  AddSceneArgs(network, &network_args);
  network->add_option("--samples", network_samples, "Packets per channel, sent at s_k = kΔ")
      ->check(CLI::Range(1LL, 100000000LL))
      ->capture_default_str();
  network->add_option("--out", network_out, "Write the realized trace (CSV, replayable)");
  network->add_flag("--json", network_json, "Print one JSON object instead of a table");

  SceneArgs run_args;
  std::string run_out = "out";
  std::string run_controller;
  CLI::App* run = app.add_subcommand("run", "Simulate the closed loop and write samples.csv and summary.json");
  AddSceneArgs(run, &run_args);
  run->add_option("--out", run_out, "Output directory (created if missing)")->capture_default_str();
  run->add_option("--controller", run_controller, "Controller: predictor, lqr or nonpredictive (default: the scene's)")
      ->check(CLI::IsMember({"predictor", "lqr", "nonpredictive"}));
  twin::engine::VideoOptions video;
  run->add_option("--video", video.path, "Write a video of the rollout (H.264/MP4; MJPG/AVI if H.264 is missing)");
  run->add_option("--video-speed", video.speed, "Playback speed of the video (1 = real time, 0.25 = slow motion)")
      ->check(CLI::PositiveNumber)->capture_default_str();
  run->add_flag("--video-panel", video.side_panel, "Add a side panel with the angle and cart-position traces");
  run->add_flag("--video-mjpg", video.mjpg, "Write MJPG in AVI (beside the given name) instead of H.264 in MP4");

  SceneArgs frame_args;
  double frame_t_s = 1.0;
  std::string frame_out = "frame.png";
  CLI::App* frame = app.add_subcommand("frame", "Simulate to time t and write that camera frame with the detection drawn");
  AddSceneArgs(frame, &frame_args);
  frame->add_option("--t", frame_t_s, "Time of the frame, s (rounded to a sampling instant)")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  frame->add_option("--out", frame_out, "PNG file")->capture_default_str();

  SceneArgs bench_args;
  std::string bench_out = "bench", bench_shard = "0/1", bench_video;
  int bench_seeds = 0, bench_jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  double bench_video_speed = 1.0;
  bool no_plots = false;
  CLI::App* bench = app.add_subcommand("bench", "Compare controllers over seeds and a delay sweep");
  AddSceneArgs(bench, &bench_args);
  bench->add_option("--out", bench_out, "Output directory")->capture_default_str();
  bench->add_option("--seeds", bench_seeds, "Number of seeds (default: the scene's bench.seeds)")->check(CLI::PositiveNumber);
  bench->add_option("--shard", bench_shard, "Run the i-th of N disjoint parts, as i/N; combine with `twin merge`")
      ->capture_default_str();
  bench->add_option("--jobs", bench_jobs, "Parallel workers, each with its own renderer")->check(CLI::PositiveNumber)->capture_default_str();
  bench->add_option("--video", bench_video, "Also write predictor and LQR side by side on the first seed");
  bench->add_option("--video-speed", bench_video_speed, "Playback speed of that video")->check(CLI::PositiveNumber);
  bench->add_flag("--no-plots", no_plots, "Skip the PNG plots");

  std::vector<std::string> merge_dirs;
  std::string merge_out;
  CLI::App* merge = app.add_subcommand("merge", "Combine the outputs of `twin bench --shard` into one result");
  merge->add_option("shards", merge_dirs, "Shard output directories")->required()->check(CLI::ExistingDirectory);
  merge->add_option("--out", merge_out, "Output directory")->required();
  merge->add_flag("--no-plots", no_plots, "Skip the PNG plots");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }

  try {
    if (*validate) {
      const Scene scene = twin::engine::LoadScene(validate_args.file, validate_args.overrides);
      std::cout << twin::engine::SceneToJson(scene).dump(2) << "\n";
      std::cerr << validate_args.file << ": valid\n";
    } else if (*design) {
      const Scene scene = twin::engine::LoadScene(design_args.file, design_args.overrides);
      const twin::control::Design d = twin::control::DesignController(scene.design);
      if (design_json) {
        std::cout << twin::engine::DesignToJson(scene, d).dump(2) << "\n";
      } else {
        std::cout << twin::engine::DesignToText(scene, d);
      }
    } else if (*run) {
      std::vector<std::string> overrides = run_args.overrides;
      if (!run_controller.empty()) overrides.push_back("simulation.controller=" + run_controller);
      const Scene scene = twin::engine::LoadScene(run_args.file, overrides);
      RunAndWrite(scene, run_out, video);
    } else if (*bench) {
      twin::engine::BenchMeta meta;
      meta.scene_file = bench_args.file;
      meta.overrides = bench_args.overrides;
      if (bench_seeds > 0) meta.overrides.push_back("bench.seeds=" + std::to_string(bench_seeds));
      meta.shard = ParseShard(bench_shard);
      const Scene scene = twin::engine::LoadScene(meta.scene_file, meta.overrides);
      if (!bench_video.empty() && scene.plant.kind != twin::engine::PlantConfig::Kind::kCartPendulum) {
        throw twin::engine::SceneError(scene.file + ": plant: a video films the cart-pendulum; this scene has an LTI plant");
      }
      twin::engine::BenchToDirectory(scene, meta, bench_out, bench_jobs, !no_plots, ::isatty(STDERR_FILENO));
      std::cout << "wrote " << bench_out << (meta.shard.count == 1 ? "/results.json and report.md" : "/runs.json (shard " + bench_shard + ")") << "\n";
      if (!bench_video.empty()) {
        std::cout << "wrote " << twin::engine::BenchVideo(scene, bench_video, bench_video_speed) << "\n";
      }
    } else if (*merge) {
      twin::engine::MergeBenchDirectories(merge_dirs, merge_out, !no_plots);
      std::cout << "wrote " << merge_out << "/results.json and report.md from " << merge_dirs.size() << " shards\n";
    } else if (*frame) {
      WriteFrame(frame_args, frame_t_s, frame_out);
    } else if (*network) {
      const Scene scene = twin::engine::LoadScene(network_args.file, network_args.overrides);
      const twin::engine::NetworkReport r = twin::engine::ExerciseNetwork(scene, network_samples);
      if (!network_out.empty()) twin::engine::WriteFileAtomically(network_out, r.trace_csv);
      std::cout << (network_json ? twin::engine::NetworkReportToJson(r).dump(2) + "\n" : twin::engine::NetworkReportToText(r));
    }
  } catch (const nlohmann::json::exception& e) {
    std::cerr << "error: a bench output file is malformed: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    // a user's mistake (scene, design, network parameters, output paths) exits 2
    const bool user = dynamic_cast<const twin::engine::SceneError*>(&e) || dynamic_cast<const twin::control::DesignError*>(&e) ||
                      dynamic_cast<const twin::engine::OutputError*>(&e) || dynamic_cast<const twin::network::NetworkError*>(&e);
    std::cerr << "error: " << e.what() << "\n";
    return user ? 2 : 1;
  }
  return 0;
}
