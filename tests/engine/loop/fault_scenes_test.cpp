// The fault scenes of scenes/faults/: each run ends in its expected status, and every
// counter of the run agrees with its samples.csv row by row.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "engine/loop/closed_loop.h"
#include "engine/loop/run_warnings.h"
#include "engine/outputs/run_files.h"
#include "engine/scene/scene.h"
#include "scene_test_util.h"

namespace twin::engine {
namespace {

using twin::testing::SourcePath;

// column name -> the count of rows where it is 1
std::map<std::string, std::int64_t> FlagCounts(const std::string& csv, std::int64_t* rows) {
  std::istringstream in(csv);
  std::string header, line;
  std::getline(in, header);
  std::vector<std::string> names;
  std::stringstream hs(header);
  for (std::string cell; std::getline(hs, cell, ',');) names.push_back(cell);
  std::map<std::string, std::int64_t> counts;
  *rows = 0;
  while (std::getline(in, line)) {
    ++*rows;
    std::stringstream ls(line);
    size_t i = 0;
    for (std::string cell; std::getline(ls, cell, ','); ++i) {
      if (i < names.size() && cell == "1") ++counts[names[i]];
    }
  }
  return counts;
}

struct FaultCase {
  std::string scene;
  RunStatus status;
};

TEST(FaultScenes, StatusAndCountersAgreeWithSamples) {
  const std::vector<FaultCase> cases = {
      {"loss_20", RunStatus::kOk},          {"loss_50", RunStatus::kOk},
      {"bursts", RunStatus::kOk},           {"beyond_N1", RunStatus::kOk},
      {"reordering_jitter", RunStatus::kOk}, {"tau_ca_beyond_delta", RunStatus::kOk},
      {"saturated_exposure", RunStatus::kOk}, {"dark_exposure", RunStatus::kFell},
      {"leaving_view", RunStatus::kFell},
  };
  for (const FaultCase& c : cases) {
    SCOPED_TRACE(c.scene);
    const Scene scene = LoadScene(SourcePath("scenes/faults/" + c.scene + ".yaml"));
    RunOptions o;
    const RunResult r = RunClosedLoop(scene, o);
    EXPECT_EQ(r.status, c.status) << ToString(r.status) << " at " << r.end_time_s;
    std::int64_t rows = 0;
    std::map<std::string, std::int64_t> n = FlagCounts(SamplesCsv(scene, r), &rows);
    EXPECT_EQ(rows, static_cast<std::int64_t>(r.samples.size()));
    EXPECT_EQ(n["sc_lost"], r.sensor_to_controller.lost);
    EXPECT_EQ(n["sc_rejected"], r.sensor_to_controller.rejected);
    EXPECT_EQ(n["ca_lost"], r.controller_to_actuator.lost);
    EXPECT_EQ(n["ca_rejected"], r.controller_to_actuator.rejected);
    EXPECT_EQ(n["beyond_N1"], r.updates_beyond_N1);
    EXPECT_EQ(r.controller_to_actuator.sent, rows);
    if (scene.vision_sensing()) {
      // a row's frame was taken and detected, taken and not detected, or never taken
      EXPECT_EQ(rows - n["detected"], r.frames_without_detection + (rows - r.frames));
      EXPECT_EQ(r.sensor_to_controller.sent, r.frames - r.frames_without_detection);
    } else {
      EXPECT_EQ(n["detected"], rows);
      EXPECT_EQ(r.sensor_to_controller.sent, rows);
    }
    // each fault shows in its counters
    const double sent = static_cast<double>(r.sensor_to_controller.sent);
    if (c.scene == "loss_20" || c.scene == "loss_50") {
      const double p = c.scene == "loss_20" ? 0.2 : 0.5;
      EXPECT_NEAR(r.sensor_to_controller.lost / sent, p, 5 * std::sqrt(p * (1 - p) / sent));
    }
    if (c.scene == "bursts") {
      EXPECT_GT(r.sensor_to_controller.lost, 0);
    }
    if (c.scene == "beyond_N1") {
      EXPECT_GT(r.updates_beyond_N1, 0);
    }
    if (c.scene == "reordering_jitter") {
      EXPECT_GT(r.sensor_to_controller.overtaking, 0);
      EXPECT_GT(r.sensor_to_controller.rejected, 0);
    }
    if (c.scene == "tau_ca_beyond_delta") {
      EXPECT_GT(r.controller_to_actuator.overtaking, 0);
    }
    if (c.scene == "dark_exposure") {
      EXPECT_EQ(r.frames_without_detection, r.frames);
    }
    // the bench out of view is warned of where it is out of view, and only there
    const bool warned = std::any_of(r.warnings.begin(), r.warnings.end(), [](const std::string& w) {
      return w.find("the bench is not all in the camera's 659×494 view") != std::string::npos;
    });
    EXPECT_EQ(warned, c.scene == "leaving_view");
    if (c.scene == "leaving_view") {
      EXPECT_GT(r.frames_without_detection, 0);
      EXPECT_LT(r.frames_without_detection, r.frames);
      EXPECT_NE(r.warnings.back().find("the pivot at the travel's right end (x = 0.5 m, y = 0 m) at (865, 389) px"),
                std::string::npos) << r.warnings.back();
    }
  }
}

// the pinhole's image decides: the camera turned away sees nothing of the bench, or
// has it behind; ground truth has no view to warn of
TEST(FaultScenes, ABenchOutOfViewIsWarnedOfPointByPoint) {
  const std::string nipvss = SourcePath("scenes/nipvss.yaml");
  EXPECT_TRUE(BenchViewWarnings(LoadScene(nipvss)).empty());
  const auto away = BenchViewWarnings(LoadScene(nipvss, {"camera.look_at_m=[3, 0.2, 0]"}));
  ASSERT_EQ(away.size(), 1u);
  for (const char* point : {"left end", "centre", "right end", "rod's tip"})
    EXPECT_NE(away[0].find(point), std::string::npos) << away[0];
  const auto behind =
      BenchViewWarnings(LoadScene(nipvss, {"camera.position_m=[0, 0.2, 1.45]", "camera.look_at_m=[0, 0.2, 3]"}));
  ASSERT_EQ(behind.size(), 1u);
  EXPECT_NE(behind[0].find("the pivot at the travel's centre (x = 0 m, y = 0 m) behind the camera"), std::string::npos)
      << behind[0];
  EXPECT_TRUE(BenchViewWarnings(LoadScene(nipvss, {"camera.look_at_m=[3, 0.2, 0]", "sensing.source=ground_truth"})).empty());
}

}  // namespace
}  // namespace twin::engine
