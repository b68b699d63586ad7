// `twin vision-check SCENE [--grid N] [--true-camera | --budget] [--json]`: the estimator's errors against the
// truth, still and moving (engine/outputs/vision_check.h).
#include <iostream>
#include <memory>

#include "engine/cli/cli.h"
#include "engine/outputs/vision_check.h"

namespace twin::cli {

Command AddVisionCheck(CLI::App& app) {
  struct Args : SceneArgs {
    int grid = 9;
    bool true_camera = false, budget = false;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("vision-check",
                                     "Measure the camera and estimator's errors against the truth on a grid of poses");
  AddSceneArgs(cmd, args.get());
  cmd->add_option("--grid", args->grid, "Poses per axis (α over ±0.45 m, θ over ±0.3 rad)")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  cmd->add_flag("--true-camera", args->true_camera,
                "Hand the estimator the true camera instead of vision.calibration (idealized)");
  cmd->add_flag(
      "--budget", args->budget,
      "The error budget instead: moving at 0.2 m/s, 0.5 rad/s, from an ideal camera with the scene's effects "
      "switched on in turn (distortion, defocus, sensor noise, motion blur, flicker, wall clutter, calibration)");
  cmd->add_flag("--json", args->json, "Print one JSON array instead of a table");
  return {
      cmd, [args] {
        const engine::Scene scene = engine::LoadScene(args->file, args->overrides);
        const auto rows = args->budget ? engine::RunErrorBudget(scene, args->grid)
                                       : engine::RunVisionCheck(scene, args->grid, args->true_camera);
        std::cout << (args->json ? engine::VisionCheckToJson(rows).dump(2) + "\n" : engine::VisionCheckToText(rows));
      }};
}

}  // namespace twin::cli
