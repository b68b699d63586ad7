// `twin calibrate SCENE --out calib.yaml [--views N] [--seed S] [--json]`: the scene's
// camera calibrated from rendered checkerboard views (vision/calibrate/checkerboard_calibration.h).
// `vision.calibration: {file: calib.yaml}` then makes the estimator use only that file.
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "engine/cli/cli.h"
#include "engine/outputs/atomic_file.h"
#include "vision/calibrate/checkerboard_calibration.h"

namespace twin::cli {
namespace {

nlohmann::json ResultJson(const vision::CalibrationResult& r) {
  const vision::Calibration& c = r.calibration;
  return {{"fx_px", c.K(0, 0)},
          {"fy_px", c.K(1, 1)},
          {"cx_px", c.K(0, 2)},
          {"cy_px", c.K(1, 2)},
          {"distortion", {c.D[0], c.D[1], c.D[2], c.D[3], c.D[4]}},
          {"plane_translation_m", {c.t[0], c.t[1], c.t[2]}},
          {"rms_reprojection_error_px", r.rms_px},
          {"plane_rms_reprojection_error_px", r.plane_rms_px},
          {"views_used", r.views_used},
          {"views_rendered", r.views_rendered}};
}

}  // namespace

Command AddCalibrate(CLI::App& app) {
  struct Args : SceneArgs {
    std::string out;
    vision::CalibrationOptions options;
    std::optional<int> cols, rows;
    std::optional<double> square_m;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("calibrate", "Calibrate the scene's camera from rendered checkerboard views");
  AddSceneArgs(cmd, args.get());
  cmd->add_option("--out", args->out, "The calibration to write (OpenCV FileStorage YAML)")->required();
  cmd->add_option("--views", args->options.views, "Checkerboard views in varied poses")
      ->check(CLI::Range(20, 500))
      ->capture_default_str();
  cmd->add_option("--seed", args->options.seed, "Seed of the views' poses and noise")->capture_default_str();
  cmd->add_option("--board-cols", args->cols, "Inner corners per row (default: the bench's checkerboard)")
      ->check(CLI::Range(3, 30));
  cmd->add_option("--board-rows", args->rows, "Inner corners per column (default: the bench's checkerboard)")
      ->check(CLI::Range(3, 30));
  cmd->add_option("--square-m", args->square_m, "Square size, m (default: the bench's checkerboard)")
      ->check(CLI::Range(0.005, 0.5));
  cmd->add_flag("--json", args->json, "Print one JSON object instead of text");
  return {cmd, [args] {
            const engine::Scene scene = engine::LoadScene(args->file, args->overrides);
            const std::filesystem::path dir = std::filesystem::path(args->out).parent_path();
            if (!dir.empty() && !std::filesystem::is_directory(dir))
              throw engine::OutputError(args->out + ": the folder " + dir.string() + " does not exist");
            vision::CalibrationOptions options = args->options;
            options.board = scene.vision.geometry.checkerboard;
            if (args->cols) options.board.cols = *args->cols;
            if (args->rows) options.board.rows = *args->rows;
            if (args->square_m) options.board.square_m = *args->square_m;
            const vision::CalibrationResult r =
                vision::CalibrateWithCheckerboard(scene.camera, scene.light, scene.vision.geometry, options);
            engine::WriteFileAtomically(args->out, vision::CalibrationYaml(r, options));
            if (args->json) {
              std::cout << ResultJson(r).dump(2) << "\n";
              return;
            }
            const vision::Calibration& c = r.calibration;
            std::ostringstream o;
            o << std::fixed << std::setprecision(3) << "views        " << r.views_used << " of " << r.views_rendered
              << " with the board found\n"
              << "fx, fy       " << c.K(0, 0) << ", " << c.K(1, 1) << " px\n"
              << "cx, cy       " << c.K(0, 2) << ", " << c.K(1, 2) << " px\n"
              << std::setprecision(5) << "k1 k2 p1 p2 k3  " << c.D[0] << " " << c.D[1] << " " << c.D[2] << " " << c.D[3]
              << " " << c.D[4] << "\n"
              << std::setprecision(4) << "rail plane   t = [" << c.t[0] << ", " << c.t[1] << ", " << c.t[2] << "] m\n"
              << std::setprecision(3) << "RMS error    " << r.rms_px << " px (views), " << r.plane_rms_px
              << " px (rail-plane board)\n"
              << "written      " << args->out << "\n";
            std::cout << o.str();
          }};
}

}  // namespace twin::cli
