// What `twin run` and `twin serve` share: the output options (--out, --video..., --frames,
// --force, --profile, --render-threads, --keep-partial) and the run that writes
// samples.csv, summary.json, compute_times.csv, the video and the frames, leaving
// nothing behind when it fails or is stopped.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "engine/cli/cli.h"
#include "engine/loop/closed_loop.h"
#include "engine/outputs/video_writer.h"

namespace twin::cli {

struct RunFlags {
  bool force = false, keep_partial = false, profile = false;
  // "auto", "1" or "2": a second renderer, in a process of its own, draws part of each
  // exposure on the second CPU; auto leaves it out with a video, whose encoder takes
  // that CPU
  std::string render_threads = "auto";
};

struct RunOutputArgs : SceneArgs {
  std::string out = "out";
  std::string frames;
  bool frames_y12 = false;
  engine::VideoOptions video;
  RunFlags flags;
};
void AddRunOutputArgs(CLI::App* cmd, RunOutputArgs* args);

// what a caller adds to the run: its options' last word (a controller from outside),
// and to summary.json once the run is over
struct RunHooks {
  std::function<void(engine::RunOptions&)> connect;
  std::function<void(const engine::RunResult&, nlohmann::json& summary)> finish;
};

void RunAndWrite(const engine::Scene& scene, const RunOutputArgs& args, const RunHooks& hooks = {});

}  // namespace twin::cli
