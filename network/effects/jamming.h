// jamming {period_s, duty, start_s, end_s}: denial of service. A jammer on the link is
// on for duty · period_s at the start of each period from start_s (until end_s); a
// packet that enters the network while it is on is lost (counted as jammed, and as
// lost by the link).
#pragma once

#include <cmath>
#include <memory>
#include <optional>

#include "network/effects/channel_effect.h"

namespace twin::network {

struct JammingConfig {
  double period_s = 1.0, duty = 0.5, start_s = 0.0, end_s = -1.0;

  template <class V>
  void Fields(V& v) {
    v.Required("period_s", period_s, core::Positive(), "the jammer's period, s");
    v.Required("duty", duty, core::Between(0, 1), "the fraction of each period it is on (from the period's start)");
    v.Field("start_s", start_s, core::NonNegative(), "when it starts, s");
    v.Field("end_s", end_s, "when it stops, s (negative: never)");
  }

  std::unique_ptr<ChannelEffect> Make() const;
};

class JammingEffect : public ChannelEffect {
 public:
  explicit JammingEffect(const JammingConfig& c) : c_(c) {}
  EffectResult Apply(double t_s, std::vector<double>&) override {
    EffectResult r;
    if (!Window{c_.start_s, c_.end_s}.Contains(t_s)) return r;
    const double phase = std::fmod(t_s - c_.start_s, c_.period_s);
    r.dropped = phase < c_.duty * c_.period_s;
    return r;
  }

 private:
  JammingConfig c_;
};

inline std::unique_ptr<ChannelEffect> JammingConfig::Make() const { return std::make_unique<JammingEffect>(*this); }

}  // namespace twin::network
