// The registered delay models: each alternative of DelayModelConfig is one file in
// delays/ (its fields, its checks and its model). Adding a model is one new file
// there and its type in the variant below; its name (kName) is spelled once.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <variant>

#include "network/delays/constant.h"
#include "network/delays/histogram.h"
#include "network/delays/lognormal.h"
#include "network/delays/pattern.h"
#include "network/delays/replay.h"
#include "network/delays/truncated_normal.h"
#include "network/delays/uniform.h"

namespace twin::network {

using DelayModelConfig = std::variant<ConstantDelay, UniformDelay, PatternDelay, TruncatedNormalDelay, LogNormalDelay,
                                      HistogramDelay, ReplayDelay>;

// Throws NetworkError for invalid parameters (negative delay, max < min, weights
// that do not sum to a positive value, a replay without its trace, ...).
inline std::unique_ptr<DelayModel> MakeDelayModel(const DelayModelConfig& config) {
  return std::visit([](const auto& c) { return c.Make(); }, config);
}

// Names the channel of a replayed delay when it gives none (no-op for the other models).
inline void NameReplay(DelayModelConfig& config, const std::string& default_channel) {
  if (auto* replay = std::get_if<ReplayDelay>(&config); replay && replay->channel.empty())
    replay->channel = default_channel;
}

}  // namespace twin::network
