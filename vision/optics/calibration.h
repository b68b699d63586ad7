// What the estimator knows of its camera, in OpenCV's conventions: the rail plane's
// pose in the camera (p_C = R p_W + t; camera x right, y down, z forward), the pinhole
// K and the Brown–Conrady distortion D = (k1, k2, p1, p2, k3) applied in normalized
// coordinates (OpenCV's order and model, calib3d "Detailed description"):
//   x' = x (1 + k1 r² + k2 r⁴ + k3 r⁶) + 2 p1 x y + p2 (r² + 2 x²)
//   y' = y (1 + k1 r² + k2 r⁴ + k3 r⁶) + p1 (r² + 2 y²) + 2 p2 x y,   r² = x² + y²
//   u = fx x' + cx,  v = fy y' + cy          (pixel centres at integer u, v)
//
// Ideal(camera) is the true camera (an idealized estimator handed the truth);
// ReadCalibration reads what `twin calibrate` wrote (an OpenCV FileStorage YAML).
#pragma once

#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/core/error.h"
#include "vision/optics/camera_model.h"
#include "vision/pixels/pixel_loops.h"

namespace twin::vision {

// a calibration that cannot be read or made: the user's input (exit code 2)
class CalibrationError : public core::UserError {
 public:
  explicit CalibrationError(const std::string& what) : core::UserError(what) {}
};

struct Calibration {
  cv::Matx33d K = cv::Matx33d::eye();
  cv::Vec<double, 5> D{0, 0, 0, 0, 0};
  cv::Matx33d R = cv::Matx33d::eye();  // world (rail plane z = 0) → camera
  cv::Vec3d t{0, 0, 1};
  int width_px = CameraConfig::kWidthPx, height_px = CameraConfig::kHeightPx;

  static Calibration Ideal(const CameraConfig& camera);

  // normalized pinhole coordinates → distorted normalized coordinates
  cv::Point2d Distort(cv::Point2d n) const;
  // pixels → undistorted normalized coordinates: iterated until the reprojection error
  // is below kUndistortEps_px, at most kUndistortIterations times (cv::undistortPoints'
  // bits with those criteria)
  static constexpr int kUndistortIterations = 100;
  static constexpr double kUndistortEps_px = 1e-12;
  std::vector<cv::Point2d> Undistort(const std::vector<cv::Point2d>& px) const;
  // K and D as the pixel loops' undistortion takes them
  pixels::Lens lens() const { return {K(0, 0), K(1, 1), K(0, 2), K(1, 2), D[0], D[1], D[2], D[3], D[4]}; }

  Pixel Project(const cv::Vec3d& p_W) const;
  // the points of the plane z = z_W seen at the pixels, (x_W, y_W); false for a ray
  // that misses the plane in front of the camera
  bool PixelsToPlane(const std::vector<cv::Point2d>& px, std::vector<cv::Point2d>* xy_W, double z_W = 0.0) const;
  // the same from undistorted normalized coordinates (Undistort's), for rays met with
  // more than one plane
  bool NormalizedToPlane(const std::vector<cv::Point2d>& n, std::vector<cv::Point2d>* xy_W, double z_W = 0.0) const;
  // the camera's centre in W
  cv::Vec3d Centre() const { return -(R.t() * t); }
  // distance of the plane's origin along the optical axis, m
  double depth_m() const { return t[2]; }
};

// Reads camera_matrix, distortion_coefficients, image_width, image_height,
// plane_rotation and plane_translation; throws CalibrationError naming the file and key.
Calibration ReadCalibration(const std::string& file);

}  // namespace twin::vision
