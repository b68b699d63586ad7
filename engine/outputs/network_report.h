// `twin network`: both channels of a scene exercised for K samples sent at s_k = kΔ
// (no vision or actuator in the loop), summarized per channel, the realized trace
// streamed as it is drawn: memory does not grow with the number of samples.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "engine/scene/scene.h"
#include "network/channel_stats.h"

namespace twin::engine {

struct NetworkReport {
  network::ChannelStats sensor_to_controller, controller_to_actuator;
  network::DelayBounds sc_bounds, ca_bounds;
  std::vector<std::string> warnings;  // bounds that break (3) or (4)-(6)
};

// Writes the realized trace of both channels (replayable CSV) to `trace` when given.
NetworkReport ExerciseNetwork(const Scene& scene, std::int64_t samples, std::ostream* trace = nullptr);

nlohmann::json NetworkReportToJson(const NetworkReport& r);
std::string NetworkReportToText(const NetworkReport& r);

}  // namespace twin::engine
