// The Section VII indices of a run (Fig. 8): mean and standard deviation of the
// cart position (MCP, SCP: the first state) and of the pendulum angle (MPA, SPA: the
// second state, 0 for a one-state plant) over the samples s_k, with RMS values,
// the largest |θ|, the RMS control effort and the final ‖x‖.
#pragma once

#include <vector>

#include "engine/loop/closed_loop.h"

namespace twin::engine {

RunMetrics ComputeMetrics(const std::vector<SampleRecord>& samples);

}  // namespace twin::engine
