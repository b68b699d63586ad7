// The gain K of (42) with the newest measurement x(s_j) in place of x̂(s_{k-1}):
//   u_k = K [x(s_j); u_{k-1}; ...; u_{k-H}]
// what (42) does without the prediction (13).
#include "control/controller.h"

namespace twin::control {
namespace {

class NonPredictive : public GainLaw {
 public:
  explicit NonPredictive(const Design& d) : GainLaw(d, d.K) {}
  LawOutput Compute(std::int64_t k, int, const Vector& x, const InputLog& log) const override {
    LawOutput out;
    out.x_used = x;
    out.u = K_ * ExtendedState(ext_, x, log.Stacked(k, ext_.history));
    return out;
  }
};

}  // namespace

ControllerInfo NonPredictiveController() {
  return {"nonpredictive", "(42) with the newest measurement in place of the prediction", false,
          &MakeLaw<NonPredictive>};
}

}  // namespace twin::control
