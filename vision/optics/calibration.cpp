#include "vision/optics/calibration.h"

#include <cmath>
#include <cstdio>
#include <opencv2/core/utils/logger.hpp>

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

namespace {

std::string Number(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", x);
  return text;
}

std::string Describe(const cv::FileNode& n) {
  if (n.isInt() || n.isReal()) return "a number";
  if (n.isString()) return "a text";
  if (n.isSeq()) return "a list";
  return "a map without rows, cols and data";
}

// an !!opencv-matrix of exactly rows × cols finite values
cv::Mat ReadMatrix(const cv::FileStorage& fs, const std::string& file, const std::string& key, int rows, int cols) {
  const cv::FileNode n = fs[key];
  auto fail = [&](const std::string& what) { throw CalibrationError(file + ": " + key + ": " + what); };
  const std::string shape = std::to_string(rows) + "×" + std::to_string(cols);
  if (n.empty() || n.isNone()) fail("missing");
  if (!n.isMap() || n["rows"].empty() || n["cols"].empty() || !n["data"].isSeq())
    fail("expected a " + shape + " !!opencv-matrix (rows, cols, dt, data), got " + Describe(n));
  if (static_cast<int>(n["rows"]) != rows || static_cast<int>(n["cols"]) != cols)
    fail("expected a " + shape + " matrix, got " + std::to_string(static_cast<int>(n["rows"])) + "×" +
         std::to_string(static_cast<int>(n["cols"])));
  if (n["data"].size() != static_cast<size_t>(rows * cols))
    fail("expected " + std::to_string(rows * cols) + " values in data, got " + std::to_string(n["data"].size()));
  cv::Mat m;
  try {
    n >> m;
  } catch (const cv::Exception& e) {
    fail("not a matrix OpenCV can read (" + e.err + ")");
  }
  m.convertTo(m, CV_64F);
  m = m.reshape(1, rows);
  for (double v : cv::Mat_<double>(m))
    if (!std::isfinite(v)) fail("values must be finite");
  return m;
}

// what a camera of this model can be: its lens (camera_model.h's 1 to 100 mm on 5.6 µm
// square pixels), its principal point on the sensor, its distortion within the scene's
// bounds, and the rail plane in front of it and not seen edge-on
void CheckCamera(const Calibration& c, const std::string& file) {
  auto fail = [&](const std::string& key, const std::string& what) {
    throw CalibrationError(file + ": " + key + ": " + what);
  };
  const double f_lo = 1e-3 / CameraConfig::kPixelSizeM, f_hi = 100e-3 / CameraConfig::kPixelSizeM;
  const double fx = c.K(0, 0), fy = c.K(1, 1);
  if (!(fx >= f_lo && fx <= f_hi && fy >= f_lo && fy <= f_hi))
    fail("camera_matrix", "fx and fy must lie in [" + Number(f_lo) + ", " + Number(f_hi) +
                              "] px (a 1 to 100 mm lens on 5.6 µm pixels), got " + Number(fx) + ", " +
                              Number(fy));
  if (std::abs(fx / fy - 1) > 0.05) fail("camera_matrix", "fx and fy differ by more than 5 % (the pixels are square)");
  if (c.K(0, 1) != 0 || c.K(1, 0) != 0 || c.K(2, 0) != 0 || c.K(2, 1) != 0 || c.K(2, 2) != 1)
    fail("camera_matrix", "expected [fx 0 cx; 0 fy cy; 0 0 1]");
  if (!(c.K(0, 2) >= 0 && c.K(0, 2) <= c.width_px - 1 && c.K(1, 2) >= 0 && c.K(1, 2) <= c.height_px - 1))
    fail("camera_matrix", "the principal point (cx, cy) must lie on the sensor");
  for (int i = 0; i < 5; ++i)
    if (!(std::abs(c.D[i]) <= 10)) fail("distortion_coefficients", "each must lie in [-10, 10] as camera.distortion's");
  if (cv::norm(c.R * c.R.t() - cv::Matx33d::eye()) > 1e-6 || cv::determinant(c.R) < 0)
    fail("plane_rotation", "not a rotation matrix");
  if (!(c.t[2] > 0)) fail("plane_translation", "the plane must lie in front of the camera");
  if (!(c.Centre()[2] >= 0.05))
    fail("plane_translation", "the camera must be at least 0.05 m in front of the rail plane (the nearest a lens "
                              "focuses), got " + Number(c.Centre()[2]) + " m");
  // the plane's normal against the optical axis: beyond 80° the rail's image is a line
  const double tilt_deg = std::acos(std::min(1.0, std::abs(c.R(2, 2)))) * 180 / M_PI;
  if (tilt_deg > 80) fail("plane_rotation", "the rail plane is seen " + Number(tilt_deg) + "° from face-on; at most 80°");
}

}  // namespace

Calibration ReadCalibration(const std::string& file) {
  cv::FileStorage fs;
  // OpenCV would print its own parse errors: they are in the message
  const cv::utils::logging::LogLevel level = cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  try {
    const bool opened = fs.open(file, cv::FileStorage::READ);
    cv::utils::logging::setLogLevel(level);
    if (!opened) throw CalibrationError(file + ": cannot open the calibration file");
  } catch (const cv::Exception& e) {
    cv::utils::logging::setLogLevel(level);
    throw CalibrationError(file + ": not an OpenCV FileStorage file (" + e.err + ")");
  }
  Calibration c;
  c.K = cv::Matx33d(ReadMatrix(fs, file, "camera_matrix", 3, 3));
  const cv::Mat D = ReadMatrix(fs, file, "distortion_coefficients", 1, 5);
  for (int i = 0; i < 5; ++i) c.D[i] = D.at<double>(0, i);
  c.R = cv::Matx33d(ReadMatrix(fs, file, "plane_rotation", 3, 3));
  const cv::Mat t = ReadMatrix(fs, file, "plane_translation", 3, 1);
  c.t = cv::Vec3d(t.at<double>(0), t.at<double>(1), t.at<double>(2));
  c.width_px = static_cast<int>(fs["image_width"].real());
  c.height_px = static_cast<int>(fs["image_height"].real());
  if (c.width_px != CameraConfig::kWidthPx || c.height_px != CameraConfig::kHeightPx)
    throw CalibrationError(file + ": image_width, image_height: " + std::to_string(c.width_px) + "×" +
                           std::to_string(c.height_px) + " is not the camera's 659×494");
  CheckCamera(c, file);
  return c;
}

}  // namespace twin::vision
