// Simulated time as an integer count of nanoseconds, so s_k = kΔ never drifts.
// Seconds appear only at the edges (scene files, logs).
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>

namespace twin::core {

using Tick = std::int64_t;  // ns

constexpr Tick kTicksPerSecond = 1'000'000'000;
// Times and delays saturate here (2^61 ns, 73 years), so that the sum of a send time
// and two delays still fits in a Tick; scenes keep runs far shorter (1e9 s at most),
// so a saturated delay is one that never ends within a run.
constexpr Tick kMaxTicks = Tick{1} << 61;
static_assert(kMaxTicks <= std::numeric_limits<Tick>::max() / 3, "a send time and two delays must fit in a Tick");

inline Tick SecondsToTicks(double s) {
  if (!(s * 1e9 < static_cast<double>(kMaxTicks))) return kMaxTicks;  // also NaN
  if (!(s * 1e9 > -static_cast<double>(kMaxTicks))) return -kMaxTicks;
  return static_cast<Tick>(std::llround(s * 1e9));
}
inline double TicksToSeconds(Tick t) { return static_cast<double>(t) * 1e-9; }

}  // namespace twin::core
