// The files of `twin run`: samples.csv (one row per sample k, named columns) and
// summary.json (status, Section VII metrics, packet counts, vision statistics).
// Deterministic for a scene and seed except `wall_s` and `realtime_factor`, and
// except everything with a `measured` vision compute time.
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "engine/loop/closed_loop.h"
#include "engine/scene/scene.h"

namespace twin::engine {

// samples.csv row by row as a run settles its samples (RunOptions::sample_sink): the
// header at once, each row buffered and written in blocks of about 1 MB
class SamplesCsvWriter {
 public:
  SamplesCsvWriter(const Scene& scene, std::ostream& out);
  void Add(const SampleRecord& s);
  void Flush();  // writes what is buffered; call once after the run

 private:
  static constexpr size_t kFlushBytes = 1 << 20;
  std::ostream& out_;
  std::string buffer_;
  Eigen::Index n_ = 0, m_ = 0;
};

// the whole of samples.csv from a run that kept its samples
std::string SamplesCsv(const Scene& scene, const RunResult& r);
// `profile`: the stages' wall times (ProfileJson) for `twin run --profile`; null: none
std::string SummaryJson(const Scene& scene, const RunResult& r, const std::string& controller,
                        const nlohmann::json& profile = nullptr);

// Wall time per stage (closed_loop.h: StageProfile), with samples.csv's rows written
// during the run and the files written after it (`outputs_s`) and the video's finishing (`video_finish_s`), and the
// real-time factor: {"stages_s": {...}, "total_s", "realtime_factor"}.
nlohmann::json ProfileJson(const RunResult& r, double outputs_s, double video_finish_s);
// the same as a table, one stage a line with its share of the total
std::string ProfileTable(const nlohmann::json& profile);

}  // namespace twin::engine
