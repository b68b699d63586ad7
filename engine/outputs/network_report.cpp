#include "engine/outputs/network_report.h"

#include <cmath>
#include <iomanip>
#include <optional>
#include <utility>
#include <sstream>

#include "engine/core/interrupt.h"
#include "engine/loop/delay_bounds.h"
#include "network/trace_io.h"

namespace twin::engine {

NetworkReport ExerciseNetwork(const Scene& scene, std::int64_t samples, std::ostream* trace) {
  const core::Tick period_ns = core::SecondsToTicks(scene.design.sampling.period_s);
  const char* sc_name = network::SensorLinkConfig::kName;
  const char* ca_name = network::ActuatorLinkConfig::kName;
  auto channels = [&] {
    return std::pair{network::Channel(scene.network.sensor_to_controller.channel, scene.simulation.seed, sc_name),
                     network::Channel(scene.network.controller_to_actuator.channel, scene.simulation.seed, ca_name)};
  };
  // first pass: counters, receivers, the trace and the median's buckets
  auto [sc, ca] = channels();
  network::LinkSummary sc_sum(scene.network.sensor_to_controller.receiver);
  network::LinkSummary ca_sum(scene.network.controller_to_actuator.receiver());
  std::optional<network::TraceCsvWriter> writer;
  if (trace) writer.emplace(*trace);
  for (std::int64_t k = 0; k < samples; ++k) {
    const network::Transmission a = sc.Send(k, k * period_ns), b = ca.Send(k, k * period_ns);
    sc_sum.Add(a);
    ca_sum.Add(b);
    if (k % 65536 == 0) core::ThrowIfStopped();  // SIGINT/SIGTERM: the trace file is removed
    if (writer) {
      writer->Row(sc_name, k, a.drawn());
      writer->Row(ca_name, k, b.drawn());
    }
  }
  NetworkReport r;
  r.sensor_to_controller = sc_sum.Finish();
  r.controller_to_actuator = ca_sum.Finish();
  // second pass: the same draws again (a channel is a function of its seed), for the median
  auto [sc2, ca2] = channels();
  for (std::int64_t k = 0; k < samples; ++k) {
    const network::Transmission a = sc2.Send(k, k * period_ns), b = ca2.Send(k, k * period_ns);
    if (!a.lost) sc_sum.median().Collect(a.network_delay_ns);
    if (!b.lost) ca_sum.median().Collect(b.network_delay_ns);
  }
  r.sensor_to_controller.delay_median_s = sc_sum.median().MedianSeconds();
  r.controller_to_actuator.delay_median_s = ca_sum.median().MedianSeconds();
  r.sc_bounds = sc.Bounds();
  r.ca_bounds = ca.Bounds();
  r.warnings = CheckDelayBounds(scene.design.sampling, r.sc_bounds, r.ca_bounds, 0.0);
  return r;
}

namespace {
nlohmann::json StatsJson(const network::ChannelStats& s, const network::DelayBounds& b) {
  return {{"sent", s.sent},
          {"lost", s.lost},
          {"accepted", s.accepted},
          {"rejected", s.rejected},
          {"overtaking", s.overtaking},
          {"held", s.held},
          {"loss_rate", s.loss_rate()},
          {"reorder_rate", s.reorder_rate()},
          {"rejection_rate", s.rejection_rate()},
          {"delay_min_s", s.delay_min_s},
          {"delay_median_s", s.delay_median_s},
          {"delay_max_s", s.delay_max_s},
          {"bound_min_s", b.min_s},
          {"bound_max_s", std::isfinite(b.max_s) ? nlohmann::json(b.max_s) : nlohmann::json(nullptr)},
          {"may_lose", b.may_lose}};
}
}  // namespace

nlohmann::json NetworkReportToJson(const NetworkReport& r) {
  return {{network::SensorLinkConfig::kName, StatsJson(r.sensor_to_controller, r.sc_bounds)},
          {network::ActuatorLinkConfig::kName, StatsJson(r.controller_to_actuator, r.ca_bounds)},
          {"warnings", r.warnings}};
}

std::string NetworkReportToText(const NetworkReport& r) {
  std::ostringstream o;
  o << std::left << std::setw(24) << "channel" << std::right << std::setw(8) << "sent" << std::setw(11) << "min_ms"
    << std::setw(11) << "median_ms" << std::setw(11) << "max_ms" << std::setw(10) << "reorder" << std::setw(10)
    << "rejected" << std::setw(10) << "lost"
    << "\n";
  auto row = [&](const char* name, const network::ChannelStats& s) {
    o << std::left << std::setw(24) << name << std::right << std::setw(8) << s.sent << std::fixed
      << std::setprecision(3) << std::setw(11) << s.delay_min_s * 1e3 << std::setw(11) << s.delay_median_s * 1e3
      << std::setw(11) << s.delay_max_s * 1e3 << std::setprecision(4) << std::setw(10) << s.reorder_rate()
      << std::setw(10) << s.rejection_rate() << std::setw(10) << s.loss_rate() << "\n";
  };
  row(network::SensorLinkConfig::kName, r.sensor_to_controller);
  row(network::ActuatorLinkConfig::kName, r.controller_to_actuator);
  for (const auto& w : r.warnings) o << "warning: " << w << "\n";
  return o.str();
}

}  // namespace twin::engine
