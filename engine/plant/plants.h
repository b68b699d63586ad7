// The registered plants: each alternative of PlantConfig is one kind's configuration
// (its fields and checks, its DesignModel and its Make, next to its implementation).
// Adding a plant is its files and its type in the variant below; a kind without
// DesignModel or Make does not compile.
#pragma once

#include <memory>
#include <variant>

#include "engine/plant/bullet_plant.h"
#include "engine/plant/linear_plant.h"

namespace twin::engine {

using PlantConfig = std::variant<CartPendulumParams, LtiPlantConfig>;

// the linear model the controllers are designed on: (90) for the cart-pendulum
inline control::PlantModel DesignModel(const PlantConfig& plant) {
  return std::visit([](const auto& p) { return p.DesignModel(); }, plant);
}

inline std::unique_ptr<Plant> MakePlant(const PlantConfig& plant, const ActuatorConfig& actuator,
                                        const DisturbanceConfig& disturbance, const PlantRunOptions& options) {
  return std::visit([&](const auto& p) { return p.Make(actuator, disturbance, options); }, plant);
}

}  // namespace twin::engine
