#include "engine/plant/plant.h"


namespace twin::engine {

const char* ToString(RunStatus s) {
  switch (s) {
    case RunStatus::kOk: return "ok";
    case RunStatus::kFell: return "fell";
    case RunStatus::kRailLimit: return "rail_limit";
    case RunStatus::kDiverged: return "diverged";
    case RunStatus::kInterrupted: return "interrupted";
    case RunStatus::kControllerLost: return "controller_lost";
  }
  return "unknown";
}

}  // namespace twin::engine
