// uniform {min_s, max_s}: uniform on [min_s, max_s].
#pragma once

#include <cmath>

#include "network/delay_model.h"

namespace twin::network {

struct UniformDelay {
  static constexpr const char* kTag = "model";
  static constexpr const char* kName = "uniform";
  double min_s = 0.0, max_s = 0.0;

  template <class V>
  void Fields(V& v) {
    v.Required("min_s", min_s, core::NonNegative(), "lower bound, s");
    v.Required("max_s", max_s, core::NonNegative(), "upper bound (≥ min_s), s");
  }
  std::optional<core::Problem> Validate() const {
    if (max_s < min_s) return core::Problem{"max_s", "must be ≥ min_s"};
    return ProblemMakingModel(*this);
  }

  class Model : public DelayModel {
   public:
    Model(double a, double b) : a_(a), b_(b) {
      RequireNonNegative(a, "min_s");
      if (!(b >= a) || !std::isfinite(b)) {
        throw NetworkError("uniform delay needs max_s ≥ min_s (got [" + FormatNumber(a) + ", " + FormatNumber(b) +
                           "])");
      }
    }
    DelayDraw Draw(std::int64_t, Rng& rng) override { return {false, rng.Uniform(a_, b_)}; }
    DelayBounds Bounds() const override { return {a_, b_, false}; }

   private:
    double a_, b_;
  };
  std::unique_ptr<DelayModel> Make() const { return std::make_unique<Model>(min_s, max_s); }
};

}  // namespace twin::network
