// truncated_normal {mean_s, std_s, min_s, max_s}: a normal law N(mean_s, std_s²)
// restricted to [min_s, max_s] (drawn by rejection); mean_s and std_s are those of
// the untruncated law (TruncatedNormalMean gives the delay's mean).
#pragma once

#include "network/delay_model.h"

namespace twin::network {

struct TruncatedNormalDelay {
  static constexpr const char* kTag = "model";
  static constexpr const char* kName = "truncated_normal";
  double mean_s = 0.0, std_s = 0.0, min_s = 0.0, max_s = 0.0;

  template <class V>
  void Fields(V& v) {
    v.Required("mean_s", mean_s, core::Any(), "mean of the untruncated normal law, s");
    v.Required("std_s", std_s, core::Positive(), "standard deviation of the untruncated law, s");
    v.Field("min_s", min_s, core::NonNegative(), "lower truncation, s");
    v.Required("max_s", max_s, core::Positive(), "upper truncation (> min_s), s");
  }
  std::optional<core::Problem> Validate() const {
    if (!(max_s > min_s)) return core::Problem{"max_s", "must be > min_s"};
    if (!(std_s > 0)) return core::Problem{"std_s", "must be > 0"};
    // rejection sampling needs the interval to hold some of the law
    const double mass = TruncatedNormalMass(mean_s, std_s, min_s, max_s);
    if (!(mass >= 1e-4)) {
      return core::Problem{"", "[min_s, max_s] holds " + FormatNumber(mass) + " of the normal law; at least 1e-4 is needed"};
    }
    return ProblemMakingModel(*this);
  }

  class Model : public DelayModel {
   public:
    Model(double mu, double sigma, double lo, double hi) : mu_(mu), sigma_(sigma), lo_(lo), hi_(hi) {
      RequireNonNegative(lo, "min_s");
      if (!(hi > lo))
        throw NetworkError("max_s must be > min_s (got [" + FormatNumber(lo) + ", " + FormatNumber(hi) + "])");
      if (!(sigma > 0.0)) throw NetworkError("std_s must be > 0 (got " + FormatNumber(sigma) + ")");
    }
    DelayDraw Draw(std::int64_t, Rng& rng) override {
      return {false, DrawTruncated([&] { return rng.Normal(mu_, sigma_); }, lo_, hi_)};
    }
    DelayBounds Bounds() const override { return {lo_, hi_, false}; }

   private:
    double mu_, sigma_, lo_, hi_;
  };
  std::unique_ptr<DelayModel> Make() const { return std::make_unique<Model>(mean_s, std_s, min_s, max_s); }
};

}  // namespace twin::network
