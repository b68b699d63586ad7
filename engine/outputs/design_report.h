// `twin design` output: the control design of a scene as text for people and as one
// JSON object for scripts (matrices as lists of rows).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "control/design.h"
#include "engine/scene/scene.h"

namespace twin::engine {

// `file`: the scene's, as the object's "scene"
nlohmann::json DesignToJson(const control::DesignSpec& spec, const control::Design& design, const std::string& file);
inline nlohmann::json DesignToJson(const Scene& scene, const control::Design& design) {
  return DesignToJson(scene.design, design, scene.file);
}

std::string DesignToText(const Scene& scene, const control::Design& design);

}  // namespace twin::engine
