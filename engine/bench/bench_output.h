// Files of `twin bench` and `twin merge` in an output directory:
//   runs.json         every run of this directory's jobs (one shard, or all)
//   bench_meta.json   the shard, the overrides, and the scene as bench_scene.h carries it:
//                     its identity by content and what the merge needs of it
//   timeseries/*.csv  samples of the first seed's nominal run per controller
//   results.json      aggregates (bench.h), report.md, and the PNG plots drawn by
//                     scripts/plot_bench.py, once all jobs are in (unsharded, or merged):
//                     fig7_timeseries, fig8_normalized, delay_margin, sweep/KEY.png
//                     per key swept alone, grid_heatmap (two-key grids), margin_survival
#pragma once

#include <string>
#include <vector>

#include "engine/bench/bench.h"

namespace twin::engine {

// Runs a bench (or one shard) and writes its files; returns the workers it ran on.
// Throws OutputError for an unwritable directory.
// A non-empty `out_dir` needs `force` (output_dir.h); SIGINT/SIGTERM remove what was
// written and throw core::Interrupted.
BenchPool BenchToDirectory(const Scene& scene, const Shard& shard, const std::string& out_dir, int workers,
                           bool plots, bool show_progress, bool force);

// Combines shard directories into `out_dir`, as one unsharded run would have written
// it, from what the shards hold (the scene's file is not opened). Throws OutputError
// when the shards are not one complete set (each i/N of one N once) of one scene,
// saying which are missing or what differs, or a shard's file is not a bench output.
void MergeBenchDirectories(const std::vector<std::string>& shard_dirs, const std::string& out_dir, bool plots, bool force);

// The controllers of `bench.controllers` side by side on the first seed (labelled).
std::string BenchVideo(const Scene& scene, const std::string& path, double speed);

}  // namespace twin::engine
