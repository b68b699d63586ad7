// The paper's baseline: the continuous LQR (96) emulated in sampled form,
//   u_k = K_lqr x(s_j)
// with the newest accepted measurement, whatever its age.
#include "control/controller.h"

namespace twin::control {
namespace {

class Lqr : public ControllerLaw {
 public:
  explicit Lqr(const Design& d) : K_(d.K_lqr) {}
  LawOutput Compute(std::int64_t, int, const Vector& x, const InputLog&) const override { return {K_ * x, x}; }

 private:
  Matrix K_;
};

}  // namespace

ControllerInfo LqrController() {
  return {"lqr", "(96): the continuous LQR gain on the newest measurement", true,
          [](const Design& d) -> std::unique_ptr<ControllerLaw> { return std::make_unique<Lqr>(d); }};
}

}  // namespace twin::control
