// `twin bench SCENE --out DIR [--seeds N] [--jobs W] [--shard i/N] [--video F]`
// (bench.h, bench_output.h).
#include <iostream>
#include <memory>
#include <thread>

#include "engine/bench/bench_output.h"
#include "engine/cli/cli.h"
#include "engine/outputs/atomic_file.h"
#include "engine/outputs/video_writer.h"

namespace twin::cli {
namespace {

engine::Shard ParseShardOption(const std::string& text) {
  const std::optional<engine::Shard> s = engine::ParseShard(text);
  if (!s) throw engine::OutputError("--shard " + text + ": expected i/N with 0 ≤ i < N");
  return *s;
}

}  // namespace

Command AddBench(CLI::App& app) {
  struct Args : SceneArgs {
    std::string out = "bench", shard = "0/1", video;
    int seeds = 0, jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    double video_speed = 1.0;
    bool no_plots = false, force = false, no_sweep = false, no_margin = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("bench", "Compare controllers over seeds, sweeps of scene keys and margins");
  AddSceneArgs(cmd, args.get());
  cmd->add_option("--out", args->out, "Output directory")->capture_default_str();
  cmd->add_option("--seeds", args->seeds, "Number of seeds (default: the scene's bench.seeds)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--shard", args->shard, "Run the i-th of N disjoint parts, as i/N; combine with `twin merge`")
      ->capture_default_str();
  cmd->add_option("--jobs", args->jobs, "Parallel workers: processes, each with its own renderer (1: in this process)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--video", args->video, "Also write the scene's controllers side by side on the first seed");
  cmd->add_option("--video-speed", args->video_speed, "Playback speed of that video")->check(CLI::PositiveNumber);
  cmd->add_flag("--no-plots", args->no_plots, "Skip the PNG plots");
  cmd->add_flag("--no-sweep", args->no_sweep, "Leave out the scene's sweep (as --set bench.sweep=null)");
  cmd->add_flag("--no-margin", args->no_margin, "Leave out the scene's margin search (as --set bench.margin=null)");
  cmd->add_flag("--force", args->force, "Use a non-empty --out: clear what twin bench writes there first");
  return {
      cmd, [args] {
        std::vector<std::string> overrides = args->overrides;
        if (args->seeds > 0) overrides.push_back("bench.seeds=" + std::to_string(args->seeds));
        // as overrides, so that the sweep's points, each loaded anew, leave them out too
        if (args->no_sweep) overrides.push_back("bench.sweep=null");
        if (args->no_margin) overrides.push_back("bench.margin=null");
        const engine::Shard shard = ParseShardOption(args->shard);
        const engine::Scene scene = engine::LoadScene(args->file, overrides);
        if (!args->video.empty()) {
          RequireCartPendulum(scene, "a video");
          engine::CheckVideoPath(args->video, args->out);
        }
        const engine::BenchPool pool = engine::BenchToDirectory(scene, shard, args->out, args->jobs,
                                                                !args->no_plots, StderrIsTerminal(), args->force);
        std::cout << "wrote " << args->out
                  << (shard.count == 1 ? "/results.json and report.md" : "/runs.json (shard " + args->shard + ")")
                  << " (" << pool.Describe() << ")\n";
        if (!args->video.empty())
          std::cout << "wrote " << engine::BenchVideo(scene, args->video, args->video_speed) << "\n";
      }};
}

}  // namespace twin::cli
