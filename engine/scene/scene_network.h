// The `network:` scene section and delay-model blocks (shared with `sensing:`).
//
//   network:
//     sensor_to_controller:
//       delay: {model: uniform, min_s: 0.0, max_s: 0.007}
//       jitter: {model: ...}            # optional, added to delay
//       loss_probability: 0.0
//       burst: {p_good_to_bad: 0.01, p_bad_to_good: 0.3, loss_good: 0, loss_bad: 0.5, congestion_delay_s: 0.01}
//       receiver: reject_stale          # or accept_all
//     controller_to_actuator:
//       delay: {model: uniform, min_s: 0.0, max_s: 0.007}
//       ordering: reject_stale          # or fifo (Assumption 2 enforced by holding)
//
// Delay models: constant {value_s}, uniform {min_s, max_s}, pattern {values_s},
// truncated_normal {mean_s, std_s, min_s, max_s}, lognormal {mean_s, std_s[, min_s, max_s]},
// histogram {edges_s, weights}, replay {file[, channel]} (file relative to the scene).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "engine/scene/scene_yaml.h"
#include "network/channel.h"

namespace twin::engine {

struct LinkConfig {
  network::ChannelConfig channel;
  network::ReceiverPolicy receiver = network::ReceiverPolicy::kRejectStale;
};

struct NetworkConfig {
  LinkConfig sensor_to_controller;
  LinkConfig controller_to_actuator;
};

inline constexpr const char* kSensorToController = "sensor_to_controller";
inline constexpr const char* kControllerToActuator = "controller_to_actuator";
inline constexpr const char* kVisionCompute = "vision_compute";  // trace channel of compute times

network::DelayModelConfig ReadDelayModel(const SceneNode& n, const std::string& scene_dir, const std::string& default_channel);

NetworkConfig ReadNetwork(const SceneNode& n, const std::string& scene_dir);

nlohmann::json DelayModelToJson(const network::DelayModelConfig& c);
nlohmann::json NetworkToJson(const NetworkConfig& net);

}  // namespace twin::engine
