// What a scene's runs warn of (and `twin validate`), each one line: the delay bounds
// the paper assumes, broken (delay_bounds.h), and a bench the camera does not see
// whole, with which frames will lack a detection.
#pragma once

#include <string>
#include <vector>

#include "engine/loop/loop_config.h"

namespace twin::engine {

// With the camera in the loop: the pivot at the cart's travel ends and centre and the
// upright rod's tip, projected through the true camera's pinhole, must lie in front of
// it and inside the 659×494 image; one warning names those that do not.
std::vector<std::string> BenchViewWarnings(const LoopConfig& config);

// DelayBoundWarnings, then BenchViewWarnings
std::vector<std::string> RunWarnings(const LoopConfig& config);

}  // namespace twin::engine
