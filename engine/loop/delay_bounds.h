// The delay bounds of a scene checked against the paper's assumptions: (3), τsc(k) ≤
// N1Δ, and (4)-(6), τca ∈ τ̄ca + (0, Δ]. Breaking them is allowed (the twin exists to
// see what happens then); each broken bound is one warning line.
#pragma once

#include <string>
#include <vector>

#include "control/design.h"
#include "engine/loop/loop_config.h"
#include "network/delay_model.h"

namespace twin::engine {

// `sender_sc_max_s` is what the sender adds to the network's τsc bound (processing,
// camera latency, compute time).
std::vector<std::string> CheckDelayBounds(const control::SamplingSpec& sampling, const network::DelayBounds& sc,
                                          const network::DelayBounds& ca, double sender_sc_max_s);

// The same for a scene's own channels and sender, as its runs warn (and `twin
// validate`): the sender adds the processing delay's bound with ground truth, the
// camera's latency and the compute time's bound with vision, all scaled as τsc is.
std::vector<std::string> DelayBoundWarnings(const LoopConfig& config);

}  // namespace twin::engine
