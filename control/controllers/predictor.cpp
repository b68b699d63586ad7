// The paper's discrete predictor-based controller:
//   u_k = K ẑ_{k-1},  ẑ_{k-1} = [x̂(s_{k-1}); u_{k-1}; ...; u_{k-H}]                (42)
// with x̂(s_{k-1}) predicted from the newest accepted x(s_j) by iterating (9)
// d = k-1-j times, i.e. (13); d = 0 uses x(s_{k-1}) as is (Remark 6). A measurement
// older than the extended state covers (d > N1 - 1) is predicted from the longer log.
#include <algorithm>

#include "control/controller.h"

namespace twin::control {
namespace {

class Predictor : public GainLaw {
 public:
  explicit Predictor(const Design& d) : GainLaw(d, d.K) {}
  LawOutput Compute(std::int64_t k, int d, const Vector& x, const InputLog& log) const override {
    const int inputs = std::max(ext_.history, ext_.N2 + d + 1);
    log.StackInto(k, inputs, history_);
    LawOutput out;
    out.x_used = PredictState(disc_, ext_, d, x, history_);
    ExtendedStateInto(ext_, out.x_used, history_, z_);
    out.u = K_ * z_;
    return out;
  }

 private:
  // the update's inputs and extended state, kept for their storage (a law serves one
  // controller, updated on one thread)
  mutable Vector history_, z_;
};

}  // namespace

ControllerInfo PredictorController() {
  return {"predictor", "(13) + (42): the gain K on the state predicted to s_{k-1}", false, &MakeLaw<Predictor>};
}

}  // namespace twin::control
