// A disturbance force's process: the horizontal force on the pendulum's centre of mass
// at non-decreasing times t_ns, drawing from the stream it is handed
// ("disturbance/force"). Each kind of disturbance.force makes its own (Make).
#pragma once

#include "engine/core/random.h"
#include "engine/core/tick.h"

namespace twin::engine {

class ForceProcess {
 public:
  virtual ~ForceProcess() = default;
  virtual double At_N(core::Tick t_ns, core::Rng& rng) = 0;
};

}  // namespace twin::engine
