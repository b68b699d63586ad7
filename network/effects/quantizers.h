// quantizer: the sender's quantization of every value it transmits, one kind of each
// alternative (kTag "type"):
//   uniform {bits, min, max}  each value clipped to [min_i, max_i] (counted as
//       saturated) and rounded to the nearest of 2^bits levels spaced
//       q_i = (max_i − min_i) / (2^bits − 1) from min_i: error ≤ q_i / 2 within range
//   logarithmic {rho, u0}  the levels ±u0 ρ^j (j an integer) and 0: a value v ≠ 0 goes
//       to the level u_j with u_j / (1 + δ) < |v| ≤ u_j / (1 − δ), δ = (1 − ρ)/(1 + ρ),
//       so that |Q(v) − v| ≤ δ |v| (the sector bound of Fu and Xie, IEEE TAC 50(11),
//       2005)
#pragma once

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "network/effects/channel_effect.h"

namespace twin::network {

struct UniformQuantizer {
  static constexpr const char* kTag = "type";
  static constexpr const char* kName = "uniform";
  int bits = 10;
  std::vector<double> min, max;  // one per value, or one for all

  template <class V>
  void Fields(V& v) {
    v.Required("bits", bits, core::Between(1, 52), "bits per value");
    v.Required("min", min, "the range's lower ends: one per value, or one for all");
    v.Required("max", max, "its upper ends (> min)");
  }
  std::optional<core::Problem> Validate() const {
    if (min.empty() || min.size() != max.size()) return core::Problem{"max", "as many values as min"};
    for (size_t i = 0; i < min.size(); ++i)
      if (!(max[i] > min[i])) return core::Problem{"max", "each must exceed its min"};
    return std::nullopt;
  }
  // the value's level and whether it was clipped
  double Level(size_t i, double v, bool& clipped) const {
    const size_t j = min.size() == 1 ? 0 : std::min(i, min.size() - 1);
    const double lo = min[j], hi = max[j], q = (hi - lo) / (std::ldexp(1.0, bits) - 1);
    clipped = v < lo || v > hi;
    return lo + q * std::round((std::clamp(v, lo, hi) - lo) / q);
  }
  std::unique_ptr<ChannelEffect> Make() const;
};

struct LogarithmicQuantizer {
  static constexpr const char* kTag = "type";
  static constexpr const char* kName = "logarithmic";
  double rho = 0.9, u0 = 1.0;

  template <class V>
  void Fields(V& v) {
    v.Required("rho", rho, core::Range{0, 1, true, true}, "the ratio of successive levels ρ, in (0, 1)");
    v.Field("u0", u0, core::Positive(), "the level of j = 0");
  }
  double delta() const { return (1 - rho) / (1 + rho); }
  // the value's level (nothing is clipped)
  double Level(size_t, double v, bool&) const {
    if (v == 0 || !std::isfinite(v)) return v;
    const double j = std::floor(std::log(std::abs(v) * (1 - delta()) / u0) / std::log(rho));
    return std::copysign(u0 * std::pow(rho, j), v);
  }
  std::unique_ptr<ChannelEffect> Make() const;
};

// either quantizer on every value of a packet
template <class Quantizer>
class QuantizerEffect : public ChannelEffect {
 public:
  explicit QuantizerEffect(const Quantizer& c) : c_(c) {}
  EffectResult Apply(double, std::vector<double>& values) override {
    EffectResult r;
    for (size_t i = 0; i < values.size(); ++i) {
      bool clipped = false;
      const double level = c_.Level(i, values[i], clipped);
      r.changed |= level != values[i];
      r.saturated += clipped;
      values[i] = level;
    }
    return r;
  }

 private:
  Quantizer c_;
};

inline std::unique_ptr<ChannelEffect> UniformQuantizer::Make() const {
  return std::make_unique<QuantizerEffect<UniformQuantizer>>(*this);
}
inline std::unique_ptr<ChannelEffect> LogarithmicQuantizer::Make() const {
  return std::make_unique<QuantizerEffect<LogarithmicQuantizer>>(*this);
}

using QuantizerConfig = std::variant<UniformQuantizer, LogarithmicQuantizer>;

}  // namespace twin::network
