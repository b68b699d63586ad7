// The time-driven controllers that close the loop, updated at s_k = kΔ, and their
// registry. Every controller shares the bookkeeping here: the log of its own inputs
// (u_i = 0 for i < 0, and u_k = 0 until a measurement has arrived, as (2) sets
// u(t) = 0 for t < t_0), the age d = k-1-j of the newest accepted measurement x(s_j),
// and the count of updates whose measurement is older than (3) allows (d > N1 - 1).
// A law maps (k, d, x(s_j), the input log) to u_k; see controllers/*.cpp.
//
// Adding a controller: one file in control/controllers/ defining a ControllerLaw and
// a `ControllerInfo NAME()`, and one X(NAME) line in controller_registry.cpp.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "control/design.h"

namespace twin::control {

struct Measurement {
  std::int64_t k = -1;  // x(s_k)
  Vector x;
};

struct ControlUpdate {
  Vector u;                // u_k
  int d = -1;              // k-1-j, -1 without a measurement
  Vector x_used;           // the state the gain acted on; empty without a measurement
  bool beyond_N1 = false;  // d > N1 - 1: older than (3) allows
  // the measurement acted on: the one given, or the newest used where the one given was
  // older than the inputs held; null without; valid until the next update
  const Measurement* used = nullptr;
};

// What a law sees at s_k: the newest accepted x(s_j) with d = k-1-j, and the log.
// The log keeps the inputs a law may still read and forgets older ones, so that its
// memory does not grow with the run: at the update s_k a law may read u_i for
// i ≥ min(k, j) - Lookback(ext) (every shipped law reads i ≥ min(k - H, j - N2),
// the extended state (50) and the prediction (13)). Measurements only get newer (older
// packets are rejected), so what is forgotten is never needed again.
class InputLog {
 public:
  explicit InputLog(int m) : m_(m) {}
  // u_i, 0 for i < 0; throws std::out_of_range for a forgotten or future index
  Vector At(std::int64_t i) const;
  // [u_{k-1}; u_{k-2}; ...; u_{k-count}] stacked
  Vector Stacked(std::int64_t k, int count) const;
  // the same into `out`, whose storage is reused when it has the size already
  void StackInto(std::int64_t k, int count, Vector& out) const;
  void Push(const Vector& u);
  // the number of inputs pushed
  std::int64_t size() const { return first_ + stored(); }
  // the inputs still held
  std::int64_t stored() const { return static_cast<std::int64_t>(values_.size()) / m_; }
  // u_i for i < before are no longer needed: they go (in batches, so that the cost
  // per input stays constant and the memory at most twice what is needed)
  void ForgetBefore(std::int64_t before);

 private:
  // u_i's m values; throws std::out_of_range for a forgotten or future index
  const double* Held(std::int64_t i) const;
  // u_i (0 for i < 0) into out's m values
  void CopyTo(std::int64_t i, double* out) const;

  int m_;
  std::int64_t first_ = 0;      // the index of the first input held
  std::vector<double> values_;  // u_first, u_first+1, ..., m values each
};

// How far before min(k, j) a law may read the log: H + N2 + 1 inputs
std::int64_t Lookback(const ExtendedSystem& ext);

struct LawOutput {
  Vector u;
  Vector x_used;
};

class ControllerLaw {
 public:
  virtual ~ControllerLaw() = default;
  virtual LawOutput Compute(std::int64_t k, int d, const Vector& x_measured, const InputLog& log) const = 0;
  // u_k at an update before any measurement has arrived: 0, as (2) sets u(t) = 0 for
  // t < t_0, unless the law says otherwise (a law given from outside, which sees
  // every update)
  virtual Vector WithoutMeasurement(std::int64_t /*k*/, int m) const { return Vector::Zero(m); }
};

// What the registered laws share: the design's discretization and extended system
// for the prediction (13), and the gain they apply.
class GainLaw : public ControllerLaw {
 protected:
  GainLaw(const Design& d, Matrix K) : disc_(d.disc), ext_(d.ext), K_(std::move(K)) {}
  Discretization disc_;
  ExtendedSystem ext_;
  Matrix K_;
};

// the factory of a law constructed from the design, for ControllerInfo::make
template <class Law>
std::unique_ptr<ControllerLaw> MakeLaw(const Design& design) {
  return std::make_unique<Law>(design);
}

class SampledController {
 public:
  // `lookback`: Lookback(the design's extended system)
  SampledController(std::unique_ptr<ControllerLaw> law, int m, int N1, std::int64_t lookback);

  // At s_k, k = 0, 1, 2, ... in order; `newest` is the measurement accepted last
  // (k' < k) or null. It may be older than one used before where the receiver accepts
  // packets out of order; Retain keeps the inputs it needs.
  ControlUpdate Update(std::int64_t k, const Measurement* newest);
  // a measurement as old as x(s_j) may still be given to Update: the inputs it needs
  // are kept until Retain is called with a later j
  void Retain(std::int64_t j) { retain_j_ = j; }

  std::int64_t updates_beyond_N1() const { return beyond_N1_; }
  std::int64_t updates_without_measurement() const { return without_measurement_; }
  // updates given a measurement older than the inputs held, which acted on the newest used
  std::int64_t updates_too_old() const { return too_old_; }
  const InputLog& log() const { return log_; }

 private:
  std::unique_ptr<ControllerLaw> law_;
  int m_, N1_;
  std::int64_t lookback_;
  std::int64_t newest_j_ = -1;  // the newest measurement's index used, -1 before the first
  std::int64_t retain_j_ = -1;  // Retain's j, -1 before the first
  Measurement newest_used_;     // the measurement of newest_j_
  InputLog log_;
  std::int64_t beyond_N1_ = 0, without_measurement_ = 0, too_old_ = 0;
};

struct ControllerInfo {
  const char* name = "";
  const char* summary = "";     // one line for --help, README and reports
  bool needs_baseline = false;  // uses the LQR gain of the `baseline` section
  std::unique_ptr<ControllerLaw> (*make)(const Design& design) = nullptr;
  bool is_baseline = false;  // the baseline itself: what a bench normalizes to by default
};
// the registered baseline controller (the one with is_baseline), null when none is
const ControllerInfo* BaselineController();

// Every registered controller, in registration order.
const std::vector<ControllerInfo>& Controllers();
// null when no controller has that name
const ControllerInfo* FindController(std::string_view name);
// "predictor, lqr, ..." for error messages
std::string ControllerNames();

// Throws DesignError for an unknown name or a law whose gain the design lacks.
SampledController MakeController(std::string_view name, const Design& design, int N1);
// a law given from outside the registry (a Python controller, say)
SampledController MakeController(std::unique_ptr<ControllerLaw> law, const Design& design, int N1);

}  // namespace twin::control
