// lognormal {mean_s, std_s[, min_s, max_s]}: a lognormal delay with the given mean
// and standard deviation (of the delay itself), optionally truncated by rejection.
#pragma once

#include <cmath>
#include <limits>

#include "network/delay_model.h"

namespace twin::network {

struct LogNormalDelay {
  static constexpr const char* kTag = "model";
  static constexpr const char* kName = "lognormal";
  double mean_s = 0.0, std_s = 0.0, min_s = 0.0;
  std::optional<double> max_s;  // unbounded when absent

  template <class V>
  void Fields(V& v) {
    v.Required("mean_s", mean_s, core::Positive(), "mean of the delay, s");
    v.Required("std_s", std_s, core::Positive(), "standard deviation of the delay, s");
    v.Field("min_s", min_s, core::NonNegative(), "lower truncation, s");
    v.Field("max_s", max_s, core::Positive(), "upper truncation (> min_s), s; none when absent");
  }
  std::optional<core::Problem> Validate() const {
    if (max_s && !(*max_s > min_s)) return core::Problem{"max_s", "must be > min_s"};
    // rejection sampling needs the interval to hold some of the law: log(delay) is
    // normal with μ, σ² of the constructor below
    const double s2 = std::log(1.0 + (std_s * std_s) / (mean_s * mean_s)), mu = std::log(mean_s) - s2 / 2.0;
    const double lo = min_s > 0 ? std::log(min_s) : -std::numeric_limits<double>::infinity();
    const double hi = max_s ? std::log(*max_s) : std::numeric_limits<double>::infinity();
    const double mass = TruncatedNormalMass(mu, std::sqrt(s2), lo, hi);
    if (!(mass >= 1e-4)) {
      return core::Problem{"", "[min_s, max_s] holds " + FormatNumber(mass) + " of the lognormal law; at least 1e-4 is needed"};
    }
    return ProblemMakingModel(*this);
  }

  class Model : public DelayModel {
   public:
    Model(double mean, double stddev, double lo, double hi) : lo_(lo), hi_(hi) {
      RequireNonNegative(lo, "min_s");
      if (!(hi > lo))
        throw NetworkError("max_s must be > min_s (got [" + FormatNumber(lo) + ", " + FormatNumber(hi) + "])");
      if (!(mean > 0.0) || !(stddev > 0.0)) throw NetworkError("a lognormal delay needs mean_s > 0 and std_s > 0");
      s2_ = std::log(1.0 + (stddev * stddev) / (mean * mean));
      mu_ = std::log(mean) - s2_ / 2.0;
    }
    DelayDraw Draw(std::int64_t, Rng& rng) override {
      return {false, DrawTruncated([&] { return std::exp(mu_ + std::sqrt(s2_) * rng.Normal()); }, lo_, hi_)};
    }
    DelayBounds Bounds() const override { return {lo_, hi_, false}; }

   private:
    double lo_, hi_, mu_ = 0, s2_ = 0;
  };
  std::unique_ptr<DelayModel> Make() const {
    return std::make_unique<Model>(mean_s, std_s, min_s, max_s.value_or(std::numeric_limits<double>::infinity()));
  }
};

}  // namespace twin::network
