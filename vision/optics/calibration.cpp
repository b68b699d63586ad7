#include "vision/optics/calibration.h"

#include <cmath>

namespace twin::vision {

Calibration Calibration::Ideal(const CameraConfig& camera) {
  Calibration c;
  c.K = cv::Matx33d(camera.fx_px(), 0, camera.cx_px(), 0, camera.fx_px(), camera.cy_px(), 0, 0, 1);
  for (int i = 0; i < 5; ++i) c.D[i] = camera.distortion[static_cast<size_t>(i)];
  // LookAt gives the OpenGL-style camera (y up, z back): flip y and z
  const CameraPose pose = LookAt(camera);
  const cv::Matx33d flip(1, 0, 0, 0, -1, 0, 0, 0, -1);
  c.R = flip * pose.R_WC.t();
  c.t = -(c.R * pose.p_WC);
  return c;
}

cv::Point2d Calibration::Distort(cv::Point2d n) const {
  const double x = n.x, y = n.y, r2 = x * x + y * y;
  const double radial = 1 + D[0] * r2 + D[1] * r2 * r2 + D[4] * r2 * r2 * r2;
  return {x * radial + 2 * D[2] * x * y + D[3] * (r2 + 2 * x * x),
          y * radial + D[2] * (r2 + 2 * y * y) + 2 * D[3] * x * y};
}

std::vector<cv::Point2d> Calibration::Undistort(const std::vector<cv::Point2d>& px) const {
  // cv::undistortPoints(px, out, K, D, noArray(), noArray(), TermCriteria(COUNT | EPS,
  // kUndistortIterations, kUndistortEps_px)) in its bits, vectorized (pixel_loops.h)
  static_assert(sizeof(cv::Point2d) == 2 * sizeof(double), "cv::Point2d is a pair of doubles");
  std::vector<cv::Point2d> out(px.size());
  if (px.empty()) return out;
  pixels::Loops().undistort(px.size(), &px[0].x, lens(), kUndistortIterations, kUndistortEps_px, &out[0].x);
  return out;
}

Pixel Calibration::Project(const cv::Vec3d& p_W) const {
  const cv::Vec3d p = R * p_W + t;
  const cv::Point2d d = Distort({p[0] / p[2], p[1] / p[2]});
  return {K(0, 0) * d.x + K(0, 2), K(1, 1) * d.y + K(1, 2)};
}

bool Calibration::PixelsToPlane(const std::vector<cv::Point2d>& px, std::vector<cv::Point2d>* xy_W, double z_W) const {
  return NormalizedToPlane(Undistort(px), xy_W, z_W);
}

bool Calibration::NormalizedToPlane(const std::vector<cv::Point2d>& n, std::vector<cv::Point2d>* xy_W,
                                    double z_W) const {
  const cv::Matx33d Rt = R.t();
  const cv::Vec3d origin = -(Rt * t);  // the camera centre in W
  xy_W->resize(n.size());
  bool all = true;
  for (size_t i = 0; i < n.size(); ++i) {
    const cv::Vec3d ray = Rt * cv::Vec3d(n[i].x, n[i].y, 1.0);
    if (std::abs(ray[2]) < 1e-12) {
      all = false;
      continue;
    }
    const double s = (z_W - origin[2]) / ray[2];
    all = all && s > 0;
    (*xy_W)[i] = {origin[0] + s * ray[0], origin[1] + s * ray[1]};
  }
  return all;
}

Calibration ReadCalibration(const std::string& file) {
  cv::FileStorage fs;
  try {
    if (!fs.open(file, cv::FileStorage::READ)) throw CalibrationError(file + ": cannot open the calibration file");
  } catch (const cv::Exception& e) {
    throw CalibrationError(file + ": not an OpenCV FileStorage file (" + e.err + ")");
  }
  auto matrix = [&](const char* key, int rows, int cols) {
    cv::Mat m;
    try {
      fs[key] >> m;
    } catch (const cv::Exception&) {
    }
    if (m.empty()) throw CalibrationError(file + ": " + key + ": missing");
    if (m.total() != static_cast<size_t>(rows * cols))
      throw CalibrationError(file + ": " + key + ": expected " + std::to_string(rows * cols) + " values, got " +
                             std::to_string(m.total()));
    m.convertTo(m, CV_64F);
    m = m.reshape(1, rows);
    for (double v : cv::Mat_<double>(m))
      if (!std::isfinite(v)) throw CalibrationError(file + ": " + key + ": values must be finite");
    return m;
  };
  Calibration c;
  cv::Mat K = matrix("camera_matrix", 3, 3), D = matrix("distortion_coefficients", 1, 5);
  cv::Mat R = matrix("plane_rotation", 3, 3), t = matrix("plane_translation", 3, 1);
  c.K = cv::Matx33d(K);
  for (int i = 0; i < 5; ++i) c.D[i] = D.at<double>(0, i);
  c.R = cv::Matx33d(R);
  c.t = cv::Vec3d(t.at<double>(0), t.at<double>(1), t.at<double>(2));
  c.width_px = static_cast<int>(fs["image_width"].real());
  c.height_px = static_cast<int>(fs["image_height"].real());
  if (c.width_px != CameraConfig::kWidthPx || c.height_px != CameraConfig::kHeightPx)
    throw CalibrationError(file + ": image_width, image_height: " + std::to_string(c.width_px) + "×" +
                           std::to_string(c.height_px) + " is not the camera's 659×494");
  if (!(c.K(0, 0) > 0 && c.K(1, 1) > 0)) throw CalibrationError(file + ": camera_matrix: fx and fy must be > 0");
  if (cv::norm(c.R * c.R.t() - cv::Matx33d::eye()) > 1e-6)
    throw CalibrationError(file + ": plane_rotation: not a rotation matrix");
  if (!(c.t[2] > 0)) throw CalibrationError(file + ": plane_translation: the plane must lie in front of the camera");
  return c;
}

}  // namespace twin::vision
