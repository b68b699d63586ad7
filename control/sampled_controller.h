// The time-driven controllers that close the loop, updated at s_k = kΔ.
//
//   kPredictor      u_k = K ẑ_{k-1},  ẑ_{k-1} = [x̂(s_{k-1}); u_{k-1}; ...; u_{k-H}]      (42)
//                   x̂(s_{k-1}) predicted from the newest accepted x(s_j) by iterating
//                   (9) d = k-1-j times, i.e. (13); d = 0 uses x(s_{k-1}) as is (Remark 6)
//   kNonPredictive  the same gain with x(s_j) in place of x̂(s_{k-1})
//   kLqr            u_k = K_lqr x(s_j): the continuous LQR (96) emulated in sampled form
//
// Before any measurement has arrived the input is 0, as (2) sets u(t) = 0 for t < t_0.
// The controller keeps its own log of every input, so a measurement older than
// the extended state covers (beyond (3), d > N1 - 1) is still predicted forward;
// such updates are counted. Inputs u_i with i < 0 are 0.
#pragma once

#include <cstdint>
#include <vector>

#include "control/design.h"

namespace twin::control {

enum class ControlLaw { kPredictor, kNonPredictive, kLqr };

struct Measurement {
  std::int64_t k = -1;  // x(s_k)
  Vector x;
};

struct ControlUpdate {
  Vector u;              // u_k
  int d = -1;            // k-1-j, -1 without a measurement
  Vector x_used;         // the state the gain acted on (x̂(s_{k-1}) or x(s_j)); empty without one
  bool beyond_N1 = false;  // d > N1 - 1: older than (3) allows
};

class SampledController {
 public:
  SampledController(ControlLaw law, const Design& design, int N1);

  // At s_k, k = 0, 1, 2, ... in order; `newest` is the newest accepted measurement
  // (k' < k) or null.
  ControlUpdate Update(std::int64_t k, const Measurement* newest);

  std::int64_t updates_beyond_N1() const { return beyond_N1_; }
  std::int64_t updates_without_measurement() const { return without_measurement_; }

 private:
  Vector Input(std::int64_t i) const;  // u_i, 0 for i < 0

  ControlLaw law_;
  Discretization disc_;
  ExtendedSystem ext_;
  Matrix K_;  // (42) gain, or K_lqr
  int n_, m_, history_, N1_;
  std::vector<Vector> inputs_;  // u_0, u_1, ...
  std::int64_t beyond_N1_ = 0, without_measurement_ = 0;
};

}  // namespace twin::control
