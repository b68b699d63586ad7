#include "engine/plant/plant.h"

#include "engine/plant/bullet_plant.h"
#include "engine/plant/linear_plant.h"

namespace twin::engine {

const char* ToString(RunStatus s) {
  switch (s) {
    case RunStatus::kOk: return "ok";
    case RunStatus::kFell: return "fell";
    case RunStatus::kRailLimit: return "rail_limit";
    case RunStatus::kDiverged: return "diverged";
  }
  return "unknown";
}

std::unique_ptr<Plant> MakePlant(const Scene& scene) {
  const std::vector<double>& x0_list = scene.simulation.initial_state;
  const Eigen::VectorXd x0 = Eigen::Map<const Eigen::VectorXd>(x0_list.data(), static_cast<Eigen::Index>(x0_list.size()));
  if (scene.plant.kind == PlantConfig::Kind::kCartPendulum) {
    BulletPlantOptions o;
    o.params = scene.plant.pendulum;
    o.actuator = scene.actuator;
    o.force = scene.disturbance.force;
    o.physics_rate_hz = scene.simulation.physics_rate_hz;
    o.fall_angle_rad = scene.simulation.fall_angle_rad;
    o.seed = scene.simulation.seed;
    return std::make_unique<BulletCartPendulum>(o, x0);
  }
  return std::make_unique<LinearPlant>(scene.plant.lti, scene.disturbance.w, x0, scene.simulation.divergence_norm);
}

}  // namespace twin::engine
