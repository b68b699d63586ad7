// The files of `twin run`: samples.csv (one row per sample k, named columns) and
// summary.json (status, Section VII metrics, packet counts, vision statistics).
// Deterministic for a scene and seed except `wall_s` and `realtime_factor`, and
// except everything with a `measured` vision compute time.
#pragma once

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "engine/loop/closed_loop.h"
#include "engine/scene/scene.h"

namespace twin::engine {

// samples.csv's columns: k, t_s, the true, measured, used and gain states (prefixes
// "", meas_, used_, gain_), used_k, u (u1, u2, ... for several inputs), d,
// processing_s, tau_sc_s, tau_ca_s and the flags detected, sc_lost, sc_rejected,
// ca_lost, ca_rejected, beyond_N1. A vector a row lacks, and a lost packet's delay,
// are empty fields.
std::vector<std::string> SamplesCsvColumns(const Scene& scene);

// samples.csv row by row as a run settles its samples (RunOptions::sample_sink): the
// header at once, each row buffered and written in blocks of about 1 MB. With
// `background`, the run's thread only copies each sample's numbers into a block of
// 4096 rows, and a thread of the writer's own turns full blocks into text and writes
// them, while the run goes on (for a run with a second CPU: the text of a row costs
// about as much as a linear plant's sample); the same text either way.
class SamplesCsvWriter {
 public:
  SamplesCsvWriter(const Scene& scene, std::ostream& out, bool background = false);
  SamplesCsvWriter(const SamplesCsvWriter&) = delete;
  SamplesCsvWriter& operator=(const SamplesCsvWriter&) = delete;
  ~SamplesCsvWriter();  // stops the thread (once it has written the block it holds)
  void Add(const SampleRecord& s);
  // writes what is buffered, waiting for the thread; call once after the run. Throws
  // what the thread's writing threw.
  void Flush();

 private:
  // a block of samples as their numbers: per row the scalars, and in `values` the
  // vectors that have the state's (or the input's) size, in the row's column order
  struct Row {
    std::int64_t k, used_k;
    double t_s, processing_s, tau_sc_s, tau_ca_s;
    int d;
    std::uint16_t bits;  // kHas* and kFlag* below
  };
  struct Block {
    std::vector<Row> rows;
    std::vector<double> values;
    void Clear() { rows.clear(), values.clear(); }
  };
  static constexpr size_t kFlushBytes = 1 << 20;
  static constexpr size_t kBlockRows = 4096;
  void Write(const Block& block);  // the block's rows as text into buffer_, drained by the 1 MB
  void Drain();                    // buffer_ to the stream
  void Hand(Block& block);         // to the thread, waiting while it still has one
  void Work();

  std::ostream& out_;
  Eigen::Index n_ = 0, m_ = 0;
  // the text, which the thread writes, and the block the run fills, on cache lines of
  // their own: sharing one, each write of either took the line from the other's CPU
  alignas(64) std::string buffer_;
  alignas(64) Block block_;
  // the thread's: the block handed over, whether one is, whether to stop, and the
  // error its writing threw
  struct Background;
  std::unique_ptr<Background> background_;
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
