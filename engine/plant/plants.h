// The registered plants: each alternative of PlantConfig is a plant's configuration
// (its fields and checks, next to its implementation), made by MakePlant. Adding a
// plant is its implementation file and one line in the variant and in MakePlant.
#pragma once

#include <memory>
#include <variant>

#include "engine/plant/bullet_plant.h"
#include "engine/plant/linear_plant.h"

namespace twin::engine {

using PlantConfig = std::variant<CartPendulumParams, LtiPlantConfig>;

// the linear model the controllers are designed on: (90) for the cart-pendulum
control::PlantModel DesignModel(const PlantConfig& plant);

struct PlantRunOptions {
  Eigen::VectorXd x0;               // x(0)
  double physics_rate_hz = 1000.0;  // simulated plants
  double fall_angle_rad = 0.8;      // cart-pendulum: |θ| beyond this is `fell`
  double divergence_norm = 1e6;     // LTI: ‖x‖ beyond this is `diverged`
  std::uint64_t seed = 1;           // the disturbance streams
};

std::unique_ptr<Plant> MakePlant(const PlantConfig& plant, const ActuatorConfig& actuator,
                                 const DisturbanceConfig& disturbance, const PlantRunOptions& options);

}  // namespace twin::engine
