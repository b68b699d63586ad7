// Simulated time as an integer count of nanoseconds, so s_k = kΔ never drifts.
// Seconds appear only at the edges (scene files, logs).
#pragma once

#include <cmath>
#include <cstdint>

namespace twin::core {

using Tick = std::int64_t;  // ns

constexpr Tick kTicksPerSecond = 1'000'000'000;

inline Tick SecondsToTicks(double s) { return static_cast<Tick>(std::llround(s * 1e9)); }
inline double TicksToSeconds(Tick t) { return static_cast<double>(t) * 1e-9; }

}  // namespace twin::core
