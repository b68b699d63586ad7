// `twin design` output: the control design of a scene as text for people and as one
// JSON object for scripts (matrices as lists of rows).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "control/design.h"
#include "engine/scene/scene.h"

namespace twin::engine {

nlohmann::json DesignToJson(const Scene& scene, const control::Design& design);

std::string DesignToText(const Scene& scene, const control::Design& design);

}  // namespace twin::engine
