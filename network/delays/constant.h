// constant {value_s}: every packet takes value_s.
#pragma once

#include "network/delay_model.h"

namespace twin::network {

struct ConstantDelay {
  static constexpr const char* kTag = "model";
  static constexpr const char* kName = "constant";
  double value_s = 0.0;

  template <class V>
  void Fields(V& v) {
    v.Required("value_s", value_s, core::NonNegative(), "the delay, s");
  }
  std::optional<core::Problem> Validate() const { return ProblemMakingModel(*this); }

  class Model : public DelayModel {
   public:
    explicit Model(double v) : v_(v) { RequireNonNegative(v, "value_s"); }
    DelayDraw Draw(std::int64_t, Rng&) override { return {false, v_}; }
    DelayBounds Bounds() const override { return {v_, v_, false}; }

   private:
    double v_;
  };
  std::unique_ptr<DelayModel> Make() const { return std::make_unique<Model>(value_s); }
};

}  // namespace twin::network
