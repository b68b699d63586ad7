// JSON mappings of the run's result types (nlohmann's type macros), shared by
// summary.json and the bench's runs.json.
#pragma once

#include <nlohmann/json.hpp>

#include "engine/loop/closed_loop.h"

namespace twin::engine {

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(RunMetrics, MCP_m, SCP_m, MPA_rad, SPA_rad, rms_theta_rad, max_abs_theta_rad,
                                   rms_alpha_m, control_effort_rms, final_state_norm)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(LinkCounters, sent, lost, accepted, rejected, overtaking, held)
}  // namespace twin::engine
namespace twin::network {
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(EffectCounts, name, packets, dropped, changed, saturated)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ReplayCounts, recorded, blocked, replayed, accepted, stale, duplicates)
}  // namespace twin::network
namespace twin::engine {
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(DelayStats, packets, min_s, median_s, p90_s, p99_s, max_s)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(KalmanCounts, fused, out_of_order, too_old, restarts)

}  // namespace twin::engine
