// A run's samples for Python: numpy columns with samples.csv's names and values
// (engine/outputs/run_files.h: SamplesCsvColumns) — k, used_k and d int64, the six
// flags bool, the rest float64 with NaN for an empty field — and the summary.
#pragma once

#include <vector>

#include "engine/loop/closed_loop.h"
#include "engine/python/bindings.h"

namespace twin::python {

py::dict SampleColumns(const engine::Scene& scene, const std::vector<engine::SampleRecord>& samples);
// one sample as {column: value}
py::dict SampleRow(const engine::Scene& scene, const engine::SampleRecord& s);
// {samples, summary (summary.json's text), warnings, status}
py::dict RunResultDict(const engine::Scene& scene, const engine::RunResult& r, const std::string& controller);

}  // namespace twin::python
