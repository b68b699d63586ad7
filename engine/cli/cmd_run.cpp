// `twin run SCENE --out DIR [--controller NAME] [--video F.mp4 ...] [--frames DIR]`: one
// closed-loop rollout; samples.csv, summary.json and, with the camera in the loop,
// compute_times.csv (replayable), and optionally a video and the raw frames with
// their truth (frames_dir.h).

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include "control/controller.h"
#include "engine/cli/cli.h"
#include "engine/cli/run_outputs.h"
#include "engine/core/cpus.h"
#include "engine/core/interrupt.h"
#include "engine/loop/vision_pipeline.h"
#include "engine/outputs/atomic_file.h"
#include "engine/outputs/frames_dir.h"
#include "engine/outputs/output_dir.h"
#include "engine/outputs/run_files.h"
#include "engine/outputs/video_codec.h"
#include "engine/outputs/video_writer.h"
#include "network/trace_io.h"
#include "vision/render/render_process.h"

namespace twin::cli {
namespace {

std::vector<std::string> ControllerNameList() {
  std::vector<std::string> names;
  for (const control::ControllerInfo& c : control::Controllers()) names.emplace_back(c.name);
  return names;
}

// --render-threads auto: two renderers when this process may run on two CPUs or more,
// writes no video and can copy its renderer (vision/render/render_process.h)
int RenderThreads(const std::string& flag, bool video) {
  if (flag != "auto") return std::stoi(flag);
  if (!vision::RenderProcess::Obstacle().empty()) return 1;
  return core::UsableCpus() >= 2 && !video ? 2 : 1;
}

// samples.csv and, with the camera, compute_times.csv (replayable with
// vision.compute_time={mode: replay, file: ...}) written row by row while the run goes
// (closed_loop.h: the sinks), so that a run's memory does not grow with its length;
// they appear when committed, compute_times.csv only when it has a row. samples.csv's
// text is made on a thread of its own where the process may run on two CPUs.
struct StreamedSamples {
  StreamedSamples(const engine::Scene& scene, const std::string& out_dir)
      : file(out_dir + "/samples.csv"), writer(scene, file.stream(), core::UsableCpus() >= 2) {
    if (scene.vision_sensing()) {
      compute_file = std::make_unique<engine::AtomicFile>(out_dir + "/compute_times.csv");
      compute_writer = std::make_unique<network::TraceCsvWriter>(compute_file->stream());
    }
  }
  void Connect(engine::RunOptions& o) {
    o.sample_sink = [this](const engine::SampleRecord& s) { writer.Add(s); };
    if (compute_writer) {
      o.compute_sink = [this](std::int64_t k, const network::TraceEntry& e) {
        compute_writer->Row(engine::ModelCompute::kComputeChannel, k, e);
        ++compute_rows;
      };
    }
    o.keep_samples = false;
  }
  void Commit() {
    writer.Flush();
    file.Commit();
    if (compute_rows > 0) compute_file->Commit();
  }
  engine::AtomicFile file;
  engine::SamplesCsvWriter writer;
  std::unique_ptr<engine::AtomicFile> compute_file;
  std::unique_ptr<network::TraceCsvWriter> compute_writer;
  std::int64_t compute_rows = 0;
};

// with --profile the summary also gets the stages' wall times (the files' own writing
// timed up to the summary) and the table is printed
void WriteRunFiles(const engine::Scene& scene, const engine::RunResult& r, const std::string& controller,
                   const std::string& out_dir, StreamedSamples& samples, const RunHooks& hooks, bool profile = false,
                   double video_finish_s = 0) {
  const auto start = std::chrono::steady_clock::now();
  samples.Commit();
  nlohmann::json stages;
  if (profile) {
    const double outputs_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    stages = engine::ProfileJson(r, outputs_s, video_finish_s);
    std::cout << engine::ProfileTable(stages);
  }
  std::string summary = engine::SummaryJson(scene, r, controller, stages);
  if (hooks.finish) {
    nlohmann::json j = nlohmann::json::parse(summary);
    hooks.finish(r, j);
    summary = j.dump(2) + "\n";
  }
  engine::WriteFileAtomically(out_dir + "/summary.json", summary);
}

// what a command that writes into --out must remove again unless its files are all
// written: the folder's files (OutputDir) and the video
struct Abandoned {
  const engine::OutputDir& out;
  engine::VideoWriter* video = nullptr;
  const engine::OutputDir* frames = nullptr;
  bool kept = false;
  ~Abandoned() {
    if (kept) return;
    if (video) video->Abandon();
    if (frames) frames->Abandon();
    out.Abandon();
  }
};

// --frames DIR: its folder and writer, which takes the run's frames beside the video
struct FramesOut {
  FramesOut(const engine::Scene& scene, const std::string& dir, bool y12, bool force, engine::RunOptions& options) {
    if (dir.empty()) return;
    RequireCartPendulum(scene, "--frames");
    out = std::make_unique<engine::OutputDir>(dir, std::vector<std::string>{"frames", "frames.csv"}, force);
    writer = std::make_unique<engine::FramesWriter>(dir, y12);
    options.frames_y12 = y12;
    options.frame_sink = [video = options.frame_sink, w = writer.get()](const engine::FrameView& f) {
      if (video) video(f);
      w->Add(f);
    };
  }
  std::unique_ptr<engine::OutputDir> out;
  std::unique_ptr<engine::FramesWriter> writer;
};

// the video's writer (null without --video), checked before anything is created; it
// takes the run's frames
std::unique_ptr<engine::VideoWriter> MakeVideo(const engine::Scene& scene, const std::string& out_dir,
                                               engine::VideoOptions video, engine::RunOptions& options) {
  if (video.path.empty()) return nullptr;
  RequireCartPendulum(scene, "a video");
  engine::CheckVideoPath(video.path, out_dir);
  video.label = options.controller + "  seed " + std::to_string(scene.simulation.seed);
  video.duration_s = scene.simulation.duration_s;
  auto writer = std::make_unique<engine::VideoWriter>(video, scene.design.sampling.period_s);
  options.frame_sink = [w = writer.get()](const engine::FrameView& f) { w->Add(f); };
  return writer;
}

// the files twin run writes into out_dir: what --force clears and an interrupted run removes
std::vector<std::string> OwnedFiles(const std::string& out_dir, const std::string& video_path) {
  std::vector<std::string> owned = {"samples.csv", "summary.json", "compute_times.csv"};
  if (video_path.empty()) return owned;
  const std::filesystem::path v(video_path);
  if (std::filesystem::absolute(v.parent_path()).lexically_normal() ==
      std::filesystem::absolute(out_dir).lexically_normal()) {
    owned.push_back(v.filename().string());
    owned.push_back(std::filesystem::path(v).replace_extension(".avi").filename().string());
  }
  return owned;
}

// the video's last frame with the run's status, and the file's name; its wall time, s
double FinishVideo(engine::VideoWriter& writer, const engine::RunResult& r) {
  const auto start = std::chrono::steady_clock::now();
  const std::string written = writer.Finish(std::string("status: ") + engine::ToString(r.status));
  std::cout << "wrote " << written << " (" << writer.codec() << ")\n";
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void PrintRun(const engine::Scene& scene, const engine::RunResult& r, const std::string& controller,
              const std::string& out_dir, double video_finish_s) {
  std::cout << "status " << engine::ToString(r.status) << " at t = " << r.end_time_s << " s (" << controller
            << ", seed " << scene.simulation.seed << "); max |θ| = " << r.metrics.max_abs_theta_rad
            << ", SCP = " << r.metrics.SCP_m << ", SPA = " << r.metrics.SPA_rad << "; "
            << r.simulated_s / std::max(r.wall_s + video_finish_s, 1e-9) << "× real time\n"
            << "wrote " << out_dir << "/samples.csv and " << out_dir << "/summary.json\n";
  if (r.frames > 0) std::cout << r.frames << " frames, " << r.frames_without_detection << " without a detection\n";
}

}  // namespace

void RunAndWrite(const engine::Scene& scene, const RunOutputArgs& args, const RunHooks& hooks) {
  const std::string& out_dir = args.out;
  const engine::VideoOptions& video = args.video;
  const RunFlags& flags = args.flags;
  engine::RunOptions options;
  options.controller = scene.simulation.controller;
  options.stop = &core::StopFlag();
  options.render_threads = RenderThreads(flags.render_threads, !video.path.empty());
  options.profile = flags.profile;
  if (StderrIsTerminal()) options.progress = ShowProgress;
  if (hooks.connect) hooks.connect(options);
  // everything is checked before anything is created
  const std::unique_ptr<engine::VideoWriter> writer = MakeVideo(scene, out_dir, video, options);
  const engine::OutputDir out(out_dir, OwnedFiles(out_dir, video.path), flags.force);
  // a run that cannot start, fails inside (no renderer, say) or is stopped leaves nothing
  Abandoned abandoned{out, writer.get()};
  const FramesOut frames(scene, args.frames, args.frames_y12, flags.force, options);
  abandoned.frames = frames.out.get();
  StreamedSamples samples(scene, out_dir);
  samples.Connect(options);
  const engine::RunResult r = engine::RunClosedLoop(scene, options);
  if (r.status == engine::RunStatus::kInterrupted) {
    if (writer) writer->Abandon();
    abandoned.video = nullptr;
    if (flags.keep_partial) {
      WriteRunFiles(scene, r, options.controller, out_dir, samples, hooks);
      if (frames.writer) frames.writer->Commit();
      abandoned.kept = true;
      std::cerr << "interrupted at t = " << r.end_time_s << " s; partial results in " << out_dir << "\n";
    }
    core::ThrowIfStopped();
  }
  const double video_finish_s = writer ? FinishVideo(*writer, r) : 0.0;
  abandoned.video = nullptr;  // the video is written
  for (const auto& w : r.warnings) std::cerr << "warning: " << w << "\n";
  WriteRunFiles(scene, r, options.controller, out_dir, samples, hooks, flags.profile, video_finish_s);
  if (frames.writer) {
    frames.writer->Commit();
    std::cout << "wrote " << frames.writer->count() << " frames and frames.csv into " << args.frames << "\n";
  }
  abandoned.kept = true;
  PrintRun(scene, r, options.controller, out_dir, video_finish_s);
}

void AddRunOutputArgs(CLI::App* cmd, RunOutputArgs* args) {
  AddSceneArgs(cmd, args);
  cmd->add_option("--out", args->out, "Output directory (created if missing; a non-empty one needs --force)")
      ->capture_default_str();
  engine::VideoOptions& video = args->video;
  cmd->add_option("--video", video.path, "Write a video of the rollout (H.264/MP4; MJPG/AVI if H.264 is missing)");
  cmd->add_option("--video-speed", video.speed, "Playback speed of the video (1 = real time, 0.25 = slow motion)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_flag("--video-panel", video.side_panel, "Add a side panel with the angle and cart-position traces");
  cmd->add_flag("--video-mjpg", video.mjpg, "Write MJPG in AVI (beside the given name) instead of H.264 in MP4");
  cmd->add_option("--video-preset", video.h264_preset,
                  "libx264's preset: faster ones write the same CRF 23 quality sooner, in a larger file")
      ->check(CLI::IsMember(std::vector<std::string>(std::begin(engine::kH264Presets), std::end(engine::kH264Presets))))
      ->capture_default_str();
  CLI::Option* frames = cmd->add_option("--frames", args->frames,
                  "Write every camera frame as the sensor gave it (PNG, no overlay) into DIR/frames and their truth "
                  "(the pose at the trigger and at mid-exposure, the detection) into DIR/frames.csv");
  cmd->add_flag("--frames-y12", args->frames_y12,
                "With --frames, also each frame's 12-bit sensor codes as a 16-bit PNG (frames/K_y12.png)")
      ->needs(frames);
  cmd->add_flag("--force", args->flags.force, "Use a non-empty --out: clear what twin run writes there first");
  cmd->add_flag("--profile", args->flags.profile,
                "Print the wall time per stage and add it to summary.json (profile: stages_s, realtime_factor)");
  cmd->add_option("--render-threads", args->flags.render_threads,
                  "Renderers that draw the camera's sub-frames: 1, 2 (the second in a process of its own) or auto "
                  "(2 where the run may use two CPUs and writes no video); the results are the same either way")
      ->check(CLI::IsMember({"auto", "1", "2"}))
      ->capture_default_str();
  cmd->add_flag("--keep-partial", args->flags.keep_partial,
                "On SIGINT/SIGTERM keep samples.csv and a summary.json with status interrupted");
}

Command AddRun(CLI::App& app) {
  struct Args : RunOutputArgs {
    std::string controller;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("run", "Simulate the closed loop and write samples.csv and summary.json");
  AddRunOutputArgs(cmd, args.get());
  cmd->add_option("--controller", args->controller, "Controller (default: the scene's): " + control::ControllerNames())
      ->check(CLI::IsMember(ControllerNameList()));
  return {cmd, [args] {
            std::vector<std::string> overrides = args->overrides;
            if (!args->controller.empty()) overrides.push_back("simulation.controller=" + args->controller);
            const engine::Scene scene = engine::LoadScene(args->file, overrides);
            RunAndWrite(scene, *args);
          }};
}

}  // namespace twin::cli
