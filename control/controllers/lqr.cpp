// The paper's baseline: the continuous LQR (96) emulated in sampled form,
//   u_k = K_lqr x(s_j)
// with the newest accepted measurement, whatever its age.
#include "control/controller.h"

namespace twin::control {
namespace {

class Lqr : public GainLaw {
 public:
  explicit Lqr(const Design& d) : GainLaw(d, d.K_lqr) {}
  LawOutput Compute(std::int64_t, int, const Vector& x, const InputLog&) const override { return {K_ * x, x}; }
};

}  // namespace

ControllerInfo LqrController() {
  return {"lqr", "(96): the continuous LQR gain on the newest measurement", true, &MakeLaw<Lqr>, true};
}

}  // namespace twin::control
