#include "engine/plant/plant.h"

#include "engine/plant/plants.h"

namespace twin::engine {

const char* ToString(RunStatus s) {
  switch (s) {
    case RunStatus::kOk: return "ok";
    case RunStatus::kFell: return "fell";
    case RunStatus::kRailLimit: return "rail_limit";
    case RunStatus::kDiverged: return "diverged";
    case RunStatus::kInterrupted: return "interrupted";
  }
  return "unknown";
}

control::PlantModel DesignModel(const PlantConfig& plant) {
  if (const auto* p = std::get_if<CartPendulumParams>(&plant)) return p->DesignModel();
  return std::get<LtiPlantConfig>(plant).model;
}

std::unique_ptr<Plant> MakePlant(const PlantConfig& plant, const ActuatorConfig& actuator,
                                 const DisturbanceConfig& disturbance, const PlantRunOptions& options) {
  if (const auto* p = std::get_if<CartPendulumParams>(&plant)) {
    BulletPlantOptions o;
    o.params = *p;
    o.actuator = actuator;
    o.force = disturbance.force;
    o.physics_rate_hz = options.physics_rate_hz;
    o.fall_angle_rad = options.fall_angle_rad;
    o.seed = options.seed;
    return std::make_unique<BulletCartPendulum>(o, options.x0);
  }
  return std::make_unique<LinearPlant>(std::get<LtiPlantConfig>(plant).model, disturbance.sine_w(), options.x0,
                                       options.divergence_norm);
}

}  // namespace twin::engine
