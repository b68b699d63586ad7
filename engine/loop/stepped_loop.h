// The closed loop of closed_loop.h driven from outside, one control update at a time
// (the Python package's twin.Env): the same events, paused before each update s_k.
#pragma once

#include <memory>

#include "engine/loop/closed_loop.h"

namespace twin::engine {

// The same loop driven from outside, one control update at a time (twin.Env): the
// events of RunClosedLoop, paused before each update s_k, whose u_k the caller gives;
// the controller's bookkeeping (d, the (3) count, samples.csv's records) is the same
// as a registered law's. options.law is not used.
class SteppedLoop {
 public:
  SteppedLoop(const LoopConfig& config, RunOptions options);
  ~SteppedLoop();
  SteppedLoop(const SteppedLoop&) = delete;
  SteppedLoop& operator=(const SteppedLoop&) = delete;
  // runs the events up to the next control update and pauses there; false when the run
  // has ended (its duration, a failure, a stop): Finish gives its result then
  bool Advance();
  // the paused update's k (-1 when none is), its time and the plant's state then
  std::int64_t k() const;
  double t_s() const;
  Eigen::VectorXd true_state() const;
  // the newest accepted measurement the update has (null before the first)
  const control::Measurement* measurement() const;
  // u_k at the paused update (it must have the input's size); its record so far
  SampleRecord Step(const Eigen::VectorXd& u);
  RunResult Finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace twin::engine
