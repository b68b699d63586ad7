// The vision pipeline's compute time that becomes part of τsc, one strategy per
// `vision.compute_time.mode`, chosen once per run:
//   measured  offset_s + scale × the estimator's steady-clock time (emulates slower
//             hardware; the only wall-clock input of a run)
//   model     drawn per frame from a delay model (stream "vision/compute")
//   replay    the per-frame times of an earlier run's compute_times.csv
#pragma once

#include <cstdint>
#include <memory>

#include "engine/loop/loop_config.h"

namespace twin::engine {

class ComputeTime {
 public:
  virtual ~ComputeTime() = default;
  // the compute time of frame k, s; `measured_s` is the estimator's wall time.
  // Throws network::NetworkError when a replayed trace has no row for k.
  virtual double Seconds(std::int64_t k, double measured_s) = 0;
  // the largest compute time the mode can give, s (measured: its fixed offset)
  virtual double Bound_s() const = 0;
  // whether Seconds reads `measured_s` (otherwise frame k's time is known before its
  // estimator runs)
  virtual bool ReadsMeasured() const { return false; }
};

std::unique_ptr<ComputeTime> MakeComputeTime(const ComputeTimeConfig& config, std::uint64_t seed);

}  // namespace twin::engine
