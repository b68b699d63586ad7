// The baseline's LQR gain (96) on the state predicted to the update instant:
//   u_k = K_lqr x̂(s_k),  x̂(s_k) from x(s_j) by iterating (9) k-j times, i.e. (13)
// with the inputs u_{k-1}, u_{k-2}, ... the controller sent (u_k itself does not act
// before s_k + τ̄ca, N2 ≥ 1). It shares the predictor's prediction and the LQR's gain,
// so it separates what the prediction buys from what the gain design (42) buys.
#include "control/controller.h"

namespace twin::control {
namespace {

class LqrPredicted : public GainLaw {
 public:
  explicit LqrPredicted(const Design& d) : GainLaw(d, d.K_lqr) {}
  LawOutput Compute(std::int64_t k, int d, const Vector& x, const InputLog& log) const override {
    // PredictState indexes the log from the target instant: [u_k; u_{k-1}; ...]
    const int steps = d + 1;
    const int m = ext_.m;
    Vector history = Vector::Zero(static_cast<Eigen::Index>(ext_.N2 + steps + 1) * m);
    history.tail(history.size() - m) = log.Stacked(k, ext_.N2 + steps);
    LawOutput out;
    out.x_used = PredictState(disc_, ext_, steps, x, history);
    out.u = K_ * out.x_used;
    return out;
  }
};

}  // namespace

ControllerInfo LqrPredictedController() {
  return {"lqr_predicted", "(96)'s LQR gain on the state predicted to s_k by (13)", true, &MakeLaw<LqrPredicted>};
}

}  // namespace twin::control
