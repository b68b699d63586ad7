// pattern {values_s}: packet k takes values_s[k mod n], a repeated pattern as (85).
#pragma once

#include <algorithm>
#include <vector>

#include "network/delay_model.h"

namespace twin::network {

struct PatternDelay {
  static constexpr const char* kTag = "model";
  static constexpr const char* kName = "pattern";
  std::vector<double> values_s;

  template <class V>
  void Fields(V& v) {
    v.Required("values_s", values_s, core::NonNegative(), "the delays of k = 0, 1, ..., n-1, repeated, s");
  }
  std::optional<core::Problem> Validate() const {
    if (values_s.empty()) return core::Problem{"values_s", "needs at least one value"};
    return ProblemMakingModel(*this);
  }

  class Model : public DelayModel {
   public:
    explicit Model(std::vector<double> v) : v_(std::move(v)) {
      if (v_.empty()) throw NetworkError("a pattern needs at least one value in values_s");
      for (double x : v_) RequireNonNegative(x, "values_s");
    }
    DelayDraw Draw(std::int64_t k, Rng&) override {
      const auto n = static_cast<std::int64_t>(v_.size());
      return {false, v_[static_cast<size_t>(((k % n) + n) % n)]};
    }
    DelayBounds Bounds() const override {
      return {*std::min_element(v_.begin(), v_.end()), *std::max_element(v_.begin(), v_.end()), false};
    }

   private:
    std::vector<double> v_;
  };
  std::unique_ptr<DelayModel> Make() const { return std::make_unique<Model>(values_s); }
};

}  // namespace twin::network
