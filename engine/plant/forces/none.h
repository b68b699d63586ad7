// disturbance.force {type: none}: no force
#pragma once

#include <cmath>
#include <memory>

#include "engine/core/fields.h"
#include "engine/core/random.h"
#include "engine/core/tick.h"
#include "engine/plant/forces/force_process.h"

namespace twin::engine {

struct NoForce {
  static constexpr const char* kTag = "type";
  static constexpr const char* kName = "none";
  template <class V>
  void Fields(V&) {}
  std::unique_ptr<ForceProcess> Make() const { return nullptr; }  // no force at all
};

}  // namespace twin::engine
