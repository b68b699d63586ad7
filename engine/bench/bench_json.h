// The bench's records as JSON (runs.json, and the runs a worker process sends back).
#pragma once

#include <nlohmann/json.hpp>

#include "engine/bench/bench.h"
#include "engine/outputs/json_types.h"

namespace twin::engine {

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(Setting, key, value)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(BenchJob, index, kind, point, settings, controller, seed)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(MarginTrial, value, survived)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(BenchRun, job, status, end_time_s, wall_s, tau_sc_bound_s, N1, metrics, trials,
                                   margin, margin_end)

}  // namespace twin::engine
