// Camera calibration as a user does it, through the same optics and sensor as the
// loop: views of a checkerboard in varied poses, cv::findChessboardCorners and
// cv::cornerSubPix on each, cv::calibrateCamera (Zhang's method with OpenCV's five
// distortion coefficients) for K and D; then a board lying in the rail plane at a
// known place and cv::solvePnP (IPPE, refined by Levenberg–Marquardt) for the plane's
// pose. The result is what the estimator may know (calibration.h), written as an
// OpenCV FileStorage YAML any OpenCV program reads.
#pragma once

#include <cstdint>
#include <string>

#include "vision/optics/calibration.h"
#include "vision/camera/camera_sensor.h"

namespace twin::vision {

struct CalibrationOptions {
  CheckerboardTarget board;
  int views = 24;
  std::uint64_t seed = 1;  // the views' poses and the frames' noise
  // the rail-plane board: its first inner corner at (x, y) in the rail plane, the
  // rows along +x, the columns down (−y), as a user lays it against the rail
  double plane_board_x_m = -0.24, plane_board_y_m = 0.35;
};

struct CalibrationResult {
  Calibration calibration;
  double rms_px = 0;        // calibrateCamera's RMS reprojection error
  double plane_rms_px = 0;  // of the rail-plane board after solvePnP
  int views_used = 0, views_rendered = 0;
};

// Throws CalibrationError when too few views show the board.
CalibrationResult CalibrateWithCheckerboard(const CameraConfig& camera, const LightConfig& light,
                                            const rig::Bodies& bench, const CalibrationOptions& options);

// The board's inner corners in its frame, row-major from (0, 0)
std::vector<cv::Point3f> BoardCorners(const CheckerboardTarget& board);
// corners of a rendered view, sub-pixel, ordered as BoardCorners from the image's
// top-left one; empty when the board is not found. cv::cornerSubPix refines them on
// the frame smoothed by a Gaussian of kCornerSmoothingSigmaPx: on edges as sharp as
// this lens makes them (a step a pixel wide) its gradient condition pulls a corner
// towards the pixel grid (pixel locking); smoothed, the gradients span the window.
// On the tilted board of the calibration test (64 samples a pixel), σ = 0, 0.5, 0.7,
// 1.0 px gave 0.055, 0.047, 0.040, 0.036 px RMS against cv::projectPoints, with mean
// offsets of at most 0.004 px; 0.7 px is below the 1.0 px where the mean offset starts
// to grow (measured with 16 samples: 0.009 px at 1.0, 0.014 px at 1.5).
inline constexpr double kCornerSmoothingSigmaPx = 0.7;
std::vector<cv::Point2f> FindCorners(const cv::Mat& frame, const CheckerboardTarget& board);

// The FileStorage YAML text (camera_matrix, distortion_coefficients, image_width,
// image_height, plane_rotation, plane_translation, rms_reprojection_error_px, ...).
std::string CalibrationYaml(const CalibrationResult& result, const CalibrationOptions& options);

}  // namespace twin::vision
