// histogram {edges_s, weights}: a bin drawn with probability ∝ its weight, then a
// delay uniform within the bin (an empirical delay distribution).
#pragma once

#include <algorithm>
#include <vector>

#include "network/delay_model.h"

namespace twin::network {

struct HistogramDelay {
  static constexpr const char* kTag = "model";
  static constexpr const char* kName = "histogram";
  std::vector<double> edges_s, weights;

  template <class V>
  void Fields(V& v) {
    v.Required("edges_s", edges_s, core::NonNegative(), "n + 1 strictly ascending bin edges, s");
    v.Required("weights", weights, core::NonNegative(), "n bin weights, not all zero");
  }
  std::optional<core::Problem> Validate() const { return ProblemMakingModel(*this); }

  class Model : public DelayModel {
   public:
    Model(std::vector<double> edges, const std::vector<double>& weights) : edges_(std::move(edges)) {
      if (edges_.size() < 2 || weights.size() != edges_.size() - 1) {
        throw NetworkError("a histogram needs n+1 ascending edges_s and n weights");
      }
      RequireNonNegative(edges_.front(), "edges_s");
      for (size_t i = 1; i < edges_.size(); ++i)
        if (!(edges_[i] > edges_[i - 1])) throw NetworkError("histogram edges_s must be strictly ascending");
      double total = 0;
      for (double w : weights) {
        if (!(w >= 0.0)) throw NetworkError("histogram weights must be ≥ 0");
        total += w;
        cumulative_.push_back(total);
      }
      if (!(total > 0.0)) throw NetworkError("histogram weights must not all be zero");
      for (double& c : cumulative_) c /= total;
    }
    DelayDraw Draw(std::int64_t, Rng& rng) override {
      const double u = rng.Uniform();
      const size_t bin = std::min<size_t>(
          std::upper_bound(cumulative_.begin(), cumulative_.end(), u) - cumulative_.begin(), cumulative_.size() - 1);
      return {false, rng.Uniform(edges_[bin], edges_[bin + 1])};
    }
    DelayBounds Bounds() const override { return {edges_.front(), edges_.back(), false}; }

   private:
    std::vector<double> edges_, cumulative_;
  };
  std::unique_ptr<DelayModel> Make() const { return std::make_unique<Model>(edges_s, weights); }
};

}  // namespace twin::network
