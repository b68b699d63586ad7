#include "engine/loop/metrics.h"

#include <algorithm>
#include <cmath>

namespace twin::engine {

RunMetrics ComputeMetrics(const std::vector<SampleRecord>& samples) {
  RunMetrics m;
  if (samples.empty()) return m;
  const double n = static_cast<double>(samples.size());
  const bool has_angle = samples.front().x_true.size() >= 2;
  double sa = 0, sa2 = 0, st = 0, st2 = 0, su2 = 0;
  for (const SampleRecord& s : samples) {
    const double a = s.x_true(0), th = has_angle ? s.x_true(1) : 0.0;
    sa += a;
    sa2 += a * a;
    st += th;
    st2 += th * th;
    su2 += s.u.squaredNorm();
    m.max_abs_theta_rad = std::max(m.max_abs_theta_rad, std::abs(th));
  }
  m.MCP_m = sa / n;
  m.SCP_m = std::sqrt(std::max(0.0, sa2 / n - m.MCP_m * m.MCP_m));
  m.MPA_rad = st / n;
  m.SPA_rad = std::sqrt(std::max(0.0, st2 / n - m.MPA_rad * m.MPA_rad));
  m.rms_alpha_m = std::sqrt(sa2 / n);
  m.rms_theta_rad = std::sqrt(st2 / n);
  m.control_effort_rms = std::sqrt(su2 / n);
  m.final_state_norm = samples.back().x_true.norm();
  return m;
}

}  // namespace twin::engine
