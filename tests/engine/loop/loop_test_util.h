// What the closed-loop tests share: a shipped scene run with overrides, and the
// modelled compute time that keeps a vision run free of the wall clock.
#pragma once

#include <string>
#include <vector>

#include "engine/loop/closed_loop.h"
#include "engine/scene/scene.h"
#include "scene_test_util.h"

namespace twin::engine::loop_test {

inline const char* const kModelledCompute =
    "vision.compute_time={mode: model, delay: {model: uniform, min_s: 0.015, max_s: 0.016}}";

inline RunResult RunScene(const std::string& scene_file, const std::vector<std::string>& overrides,
                          const std::string& c = "predictor") {
  const Scene scene = LoadScene(twin::testing::SourcePath(scene_file), overrides);
  RunOptions o;
  o.controller = c;
  return RunClosedLoop(scene, o);
}

}  // namespace twin::engine::loop_test
