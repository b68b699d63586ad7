// The effects on one link's packets (effects/): the sender's quantizer, then an
// attacker's jamming and deception, applied in that order to each packet as it enters
// the network; with the counts of what each did (summary.json's link `effects`).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "network/effects/deception.h"
#include "network/effects/jamming.h"
#include "network/effects/quantizers.h"
#include "network/effects/replay.h"

namespace twin::network {

struct EffectCounts {
  std::string name;  // quantizer, jamming, deception
  std::int64_t packets = 0, dropped = 0, changed = 0, saturated = 0;
};

// what a replay attack did
struct ReplayCounts {
  std::int64_t recorded = 0, blocked = 0, replayed = 0, accepted = 0, stale = 0, duplicates = 0;
};

struct ChannelEffectsConfig {
  std::optional<QuantizerConfig> quantizer;
  std::optional<JammingConfig> jamming;
  std::optional<DeceptionConfig> deception;
  std::optional<ReplayConfig> replay;  // the loop's (sensor-to-controller only)

  template <class V>
  void Fields(V& v) {
    v.Field("quantizer", quantizer, "the sender's quantization of each value it sends");
    v.Field("jamming", jamming, "denial of service: packets sent while a periodic jammer is on are lost");
    v.Field("deception", deception, "false data: a bias or ramp added to chosen values in a time window");
    v.Field("replay", replay,
            "sensor_to_controller: recorded packets sent again later with their original time stamps");
  }
};

class ChannelEffects {
 public:
  explicit ChannelEffects(const ChannelEffectsConfig& c) {
    if (c.quantizer) Add("quantizer", std::visit([](const auto& q) { return q.Make(); }, *c.quantizer));
    if (c.jamming) Add("jamming", c.jamming->Make());
    if (c.deception) Add("deception", c.deception->Make());
  }
  bool empty() const { return effects_.empty(); }
  // the packet's values changed in place; true where it is dropped
  bool Apply(double t_s, std::vector<double>& values) {
    for (size_t i = 0; i < effects_.size(); ++i) {
      const EffectResult r = effects_[i]->Apply(t_s, values);
      EffectCounts& c = counts_[i];
      ++c.packets;
      c.dropped += r.dropped;
      c.changed += r.changed;
      c.saturated += r.saturated;
      if (r.dropped) return true;
    }
    return false;
  }
  const std::vector<EffectCounts>& counts() const { return counts_; }

 private:
  void Add(const char* name, std::unique_ptr<ChannelEffect> e) {
    effects_.push_back(std::move(e));
    counts_.push_back({name});
  }
  std::vector<std::unique_ptr<ChannelEffect>> effects_;
  std::vector<EffectCounts> counts_;
};

}  // namespace twin::network
