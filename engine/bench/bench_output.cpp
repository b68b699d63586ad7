#include "engine/bench/bench_output.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/core/interrupt.h"
#include "engine/outputs/atomic_file.h"
#include "engine/outputs/output_dir.h"
#include "engine/outputs/program.h"
#include "engine/outputs/video_writer.h"

namespace twin::engine {
namespace fs = std::filesystem;

namespace {

void Plots(const std::string& out_dir) {
  const std::optional<std::string> script = FindScript("plot_bench.py");
  if (!script) {
    std::cerr << "warning: the plots were not drawn (plot_bench.py is not installed beside this twin)\n";
    return;
  }
  // Debian's interpreter, which python3-matplotlib serves, before any other on PATH
  const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  if (RunProgram({python, *script, out_dir}) != 0) {
    std::cerr << "warning: the plots were not drawn (" << *script << " failed; is python3-matplotlib installed?)\n";
  }
}

void WriteAggregates(const Scene& scene, const std::vector<BenchRun>& runs, const std::string& out_dir, bool plots) {
  nlohmann::json results;
  try {
    results = BenchResults(scene, runs);
  } catch (const std::runtime_error& e) {
    throw OutputError(out_dir + ": " + e.what());
  }
  WriteFileAtomically(out_dir + "/results.json", results.dump(2) + "\n");
  WriteFileAtomically(out_dir + "/report.md", BenchReport(scene, results, runs));
  if (plots) Plots(out_dir);
}

nlohmann::json MetaToJson(const BenchMeta& m) {
  return {{"scene_file", fs::absolute(m.scene_file).string()},
          {"overrides", m.overrides},
          {"shard", std::to_string(m.shard.index) + "/" + std::to_string(m.shard.count)}};
}

// what `twin bench` and `twin merge` write in their folder
const std::vector<std::string> kBenchFiles = {"runs.json",           "bench_meta.json",    "results.json",
                                              "report.md",           "timeseries",         "fig7_timeseries.png",
                                              "fig8_normalized.png", "delay_margin.png",   "sweep",
                                              "grid_heatmap.png",    "margin_survival.png"};

// the output folder with its timeseries/ (see output_dir.h)
OutputDir MakeDirs(const std::string& dir, bool force) {
  OutputDir out(dir, kBenchFiles, force);
  std::error_code ec;
  fs::create_directories(fs::path(dir) / "timeseries", ec);
  if (ec) throw OutputError(dir + ": cannot create the output directory: " + ec.message());
  return out;
}

}  // namespace

BenchPool BenchToDirectory(const Scene& scene, const BenchMeta& meta, const std::string& out_dir, int workers,
                           bool plots, bool show_progress, bool force) {
  const OutputDir out = MakeDirs(out_dir, force);
  auto progress = [&](int done, int total) {
    if (show_progress) std::fprintf(stderr, "\r  %d / %d runs", done, total), std::fflush(stderr);
  };
  std::vector<std::pair<std::string, std::string>> series;
  std::vector<BenchRun> runs;
  BenchPool pool;
  try {
    runs = RunBench(
        scene, meta.shard, workers, progress,
        [&](const BenchJob& j, const std::string& csv) { series.emplace_back(j.controller, csv); }, &pool);
  } catch (const core::Interrupted&) {
    out.Abandon();
    throw;
  }
  if (show_progress) std::fprintf(stderr, "\n");
  for (const auto& [name, csv] : series) WriteFileAtomically(out_dir + "/timeseries/" + name + ".csv", csv);
  WriteFileAtomically(out_dir + "/runs.json", RunsToJson(runs).dump(1) + "\n");
  WriteFileAtomically(out_dir + "/bench_meta.json", MetaToJson(meta).dump(2) + "\n");
  if (meta.shard.count == 1) WriteAggregates(scene, runs, out_dir, plots);
  return pool;
}

void MergeBenchDirectories(const std::vector<std::string>& shard_dirs, const std::string& out_dir, bool plots,
                           bool force) {
  std::vector<BenchRun> runs;
  nlohmann::json first_meta;
  // a shard's file that is not what a bench writes is the user's to mend, named
  auto read_json = [](const std::string& file, const auto& use) {
    std::ifstream in(file);
    if (!in) throw OutputError(file + ": not a bench output (missing)");
    try {
      use(nlohmann::json::parse(in));
    } catch (const nlohmann::json::exception& e) {
      throw OutputError(file + ": not a bench output file of this version (" + e.what() + ")");
    }
  };
  for (const std::string& dir : shard_dirs) {
    nlohmann::json meta;
    read_json(dir + "/bench_meta.json", [&](const nlohmann::json& j) {
      meta = j;
      (void)meta.at("scene_file").get<std::string>();
      (void)meta.at("overrides").get<std::vector<std::string>>();
    });
    if (first_meta.is_null()) {
      first_meta = meta;
    } else if (meta["scene_file"] != first_meta["scene_file"] || meta["overrides"] != first_meta["overrides"]) {
      throw OutputError(dir + ": this shard ran another scene or other overrides than " + shard_dirs.front());
    }
    read_json(dir + "/runs.json", [&](const nlohmann::json& j) {
      for (const BenchRun& r : RunsFromJson(j)) runs.push_back(r);
    });
  }
  const Scene scene =
      LoadScene(first_meta["scene_file"].get<std::string>(), first_meta["overrides"].get<std::vector<std::string>>());
  MakeDirs(out_dir, force);
  for (const std::string& dir : shard_dirs) {
    if (!fs::exists(fs::path(dir) / "timeseries")) continue;
    for (const auto& e : fs::directory_iterator(fs::path(dir) / "timeseries")) {
      fs::copy_file(e.path(), fs::path(out_dir) / "timeseries" / e.path().filename(),
                    fs::copy_options::overwrite_existing);
    }
  }
  std::sort(runs.begin(), runs.end(), [](const BenchRun& a, const BenchRun& b) { return a.job.index < b.job.index; });
  WriteFileAtomically(out_dir + "/runs.json", RunsToJson(runs).dump(1) + "\n");
  BenchMeta merged;
  merged.scene_file = first_meta["scene_file"].get<std::string>();
  merged.overrides = first_meta["overrides"].get<std::vector<std::string>>();
  WriteFileAtomically(out_dir + "/bench_meta.json", MetaToJson(merged).dump(2) + "\n");
  WriteAggregates(scene, runs, out_dir, plots);
}

std::string BenchVideo(const Scene& scene, const std::string& path, double speed) {
  std::vector<std::string> parts;
  for (const std::string& c : scene.bench.controllers) {
    Scene s = scene;
    s.simulation.seed = scene.bench.first_seed;
    s.simulation.controller = c;
    VideoOptions v;
    v.path = (fs::path(path).parent_path() / (".part_" + c + ".mp4")).string();
    v.speed = speed;
    v.label = c + "  seed " + std::to_string(s.simulation.seed);
    VideoWriter writer(v, s.design.sampling.period_s);
    RunOptions o;
    o.controller = c;
    o.frame_sink = [&](const FrameView& f) { writer.Add(f); };
    o.stop = &core::StopFlag();
    const RunResult r = RunClosedLoop(s, o);
    if (r.status == RunStatus::kInterrupted) {
      writer.Abandon();
      for (const std::string& p : parts) fs::remove(p);
      core::ThrowIfStopped();
    }
    parts.push_back(writer.Finish(std::string("status: ") + ToString(r.status)));
  }
  std::vector<std::unique_ptr<VideoDecoder>> inputs;
  for (const std::string& p : parts) {
    inputs.push_back(OpenVideoDecoder(p));
    if (!inputs.back()) throw OutputError(p + ": cannot read back the video just written");
  }
  const double fps = inputs.front()->fps();
  std::vector<cv::Mat> last(inputs.size());
  cv::Mat frame, row;
  VideoFile out;
  // a shorter run holds its last frame (its status) until the longest one ends
  for (;;) {
    bool any = false;
    for (size_t i = 0; i < inputs.size(); ++i) {
      if (inputs[i]->Read(frame)) {
        last[i] = frame.clone();
        any = true;
      }
    }
    if (!any) break;
    cv::hconcat(last, row);
    if (!out.encoder) out = OpenVideoFile(path, fps, row.size());
    out.encoder->Write(row);
  }
  CloseVideoFile(out);
  for (const std::string& p : parts) fs::remove(p);
  return out.path;
}

}  // namespace twin::engine
