// `twin network`: both channels of a scene exercised for K samples sent at s_k = kΔ
// (no vision or actuator in the loop), summarized per channel, with the realized trace.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "engine/scene/scene.h"
#include "network/channel_stats.h"

namespace twin::engine {

struct NetworkReport {
  network::ChannelStats sensor_to_controller, controller_to_actuator;
  network::DelayBounds sc_bounds, ca_bounds;
  std::string trace_csv;              // both channels, replayable
  std::vector<std::string> warnings;  // bounds that break (3) or (4)-(6)
};

NetworkReport ExerciseNetwork(const Scene& scene, std::int64_t samples);

nlohmann::json NetworkReportToJson(const NetworkReport& r);
std::string NetworkReportToText(const NetworkReport& r);

}  // namespace twin::engine
