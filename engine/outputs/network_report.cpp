#include "engine/outputs/network_report.h"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "engine/loop/delay_bounds.h"
#include "network/trace_io.h"

namespace twin::engine {

NetworkReport ExerciseNetwork(const Scene& scene, std::int64_t samples) {
  const core::Tick period_ns = core::SecondsToTicks(scene.design.sampling.period_s);
  network::Channel sc(scene.network.sensor_to_controller.channel, scene.simulation.seed,
                      network::SensorLinkConfig::kName);
  network::Channel ca(scene.network.controller_to_actuator.channel, scene.simulation.seed,
                      network::ActuatorLinkConfig::kName);
  std::vector<network::Transmission> sc_sent, ca_sent;
  for (std::int64_t k = 0; k < samples; ++k) {
    sc_sent.push_back(sc.Send(k, k * period_ns));
    ca_sent.push_back(ca.Send(k, k * period_ns));
  }
  NetworkReport r;
  r.sensor_to_controller = network::Summarize(sc_sent, scene.network.sensor_to_controller.receiver);
  r.controller_to_actuator = network::Summarize(ca_sent, scene.network.controller_to_actuator.receiver());
  r.sc_bounds = sc.Bounds();
  r.ca_bounds = ca.Bounds();
  r.warnings = CheckDelayBounds(scene.design.sampling, r.sc_bounds, r.ca_bounds, 0.0);
  std::ostringstream csv;
  network::WriteTraceCsv(
      csv, {{network::SensorLinkConfig::kName, &sc.realized()}, {network::ActuatorLinkConfig::kName, &ca.realized()}});
  r.trace_csv = csv.str();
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
