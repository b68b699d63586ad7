// The files of `twin run`: samples.csv (one row per sample k, named columns) and
// summary.json (status, Section VII metrics, packet counts, vision statistics).
// Deterministic for a scene and seed except `wall_s` and `realtime_factor`, and
// except everything with a `measured` vision compute time.
#pragma once

#include <string>

#include "engine/loop/closed_loop.h"
#include "engine/scene/scene.h"

namespace twin::engine {

std::string SamplesCsv(const Scene& scene, const RunResult& r);
std::string SummaryJson(const Scene& scene, const RunResult& r, const std::string& controller);

}  // namespace twin::engine
