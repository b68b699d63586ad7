#include "engine/plant.h"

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

}  // namespace twin::engine
