// The scene's controller and baseline sections resolved into the design's
// ControllerSpec and BaselineSpec (control/design.h): poles mapped to the z-plane and
// checked, weights given as diagonals made square, the baseline's model built. Internal
// to the scene library (scene.cpp's ResolveScene); a problem fails at its key.
#pragma once

#include "engine/scene/scene.h"

namespace twin::engine {

void ResolveController(Scene& s, const SceneNode& root);
void ResolveBaseline(Scene& s, const SceneNode& root);

}  // namespace twin::engine
