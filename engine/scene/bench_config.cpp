// The `bench:` section's sweep axes (scene.h): their checks and their values, and the
// text a swept number is set with.
#include <cmath>
#include <cstdio>

#include "engine/scene/scene.h"

namespace twin::engine {

std::optional<core::Problem> SweepAxis::Validate() const {
  const bool listed = !values.empty(), stepped = from || to || steps > 0;
  if (listed == stepped) return core::Problem{"", "give either 'values' or 'from', 'to' and 'steps'"};
  if (stepped && !(from && to && steps >= 2)) return core::Problem{"", "'from', 'to' and 'steps' (≥ 2) go together"};
  if (stepped && spacing == Spacing::kLog && !(*from > 0 && *to > 0))
    return core::Problem{"spacing", "log spacing needs from > 0 and to > 0"};
  if (key.rfind("bench", 0) == 0 || key == "simulation.seed")
    return core::Problem{"key", "'" + key + "' cannot be swept (the bench sets it)"};
  return std::nullopt;
}

std::vector<std::string> SweepAxis::Values() const {
  if (!values.empty()) return values;
  std::vector<std::string> out;
  for (int i = 0; i < steps; ++i) {
    const double u = static_cast<double>(i) / (steps - 1);
    const double v = spacing == Spacing::kLog ? *from * std::pow(*to / *from, u) : *from + (*to - *from) * u;
    char text[32];
    std::snprintf(text, sizeof text, "%.12g", v);
    out.emplace_back(text);
  }
  return out;
}

std::string OverrideNumber(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

}  // namespace twin::engine
