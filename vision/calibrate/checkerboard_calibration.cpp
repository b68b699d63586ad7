#include "vision/calibrate/checkerboard_calibration.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "engine/core/random.h"

namespace twin::vision {
namespace {

cv::Matx33d Rotation(double rx, double ry, double rz) {
  cv::Matx33d R;
  cv::Rodrigues(cv::Vec3d(rx, 0, 0), R);
  cv::Matx33d Ry, Rz;
  cv::Rodrigues(cv::Vec3d(0, ry, 0), Ry);
  cv::Rodrigues(cv::Vec3d(0, 0, rz), Rz);
  return Rz * Ry * R;
}

}  // namespace

std::vector<cv::Point3f> BoardCorners(const CheckerboardTarget& board) {
  std::vector<cv::Point3f> p;
  for (int j = 0; j < board.rows; ++j)
    for (int i = 0; i < board.cols; ++i)
      p.emplace_back(static_cast<float>(i * board.square_m), static_cast<float>(j * board.square_m), 0.0f);
  return p;
}

std::vector<cv::Point2f> FindCorners(const cv::Mat& frame, const CheckerboardTarget& board) {
  std::vector<cv::Point2f> corners;
  const cv::Size size(board.cols, board.rows);
  if (!cv::findChessboardCorners(frame, size, corners, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE))
    return {};
  cv::Mat smoothed;
  frame.convertTo(smoothed, CV_32F);
  cv::GaussianBlur(smoothed, smoothed, cv::Size(0, 0), kCornerSmoothingSigmaPx);
  cv::cornerSubPix(smoothed, corners, cv::Size(5, 5), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 100, 1e-4));
  // OpenCV may start from either end of the grid: start from the top-left corner
  if (corners.front().x + corners.front().y > corners.back().x + corners.back().y)
    std::reverse(corners.begin(), corners.end());
  return corners;
}

namespace {

// the views a user takes: boards across the image, tilted up to 35°, each kept where
// its corners are found; views_rendered counts them all
struct Views {
  std::vector<std::vector<cv::Point3f>> object_points;
  std::vector<std::vector<cv::Point2f>> image_points;
  int rendered = 0;
};

Views TakeViews(CameraSensor& sensor, const Calibration& truth, const CalibrationOptions& o, core::Rng& noise) {
  const std::vector<cv::Point3f> object = BoardCorners(o.board);
  const cv::Vec3d centre((o.board.cols - 1) * o.board.square_m / 2, (o.board.rows - 1) * o.board.square_m / 2, 0);
  core::Rng poses(o.seed, "calibrate/poses");
  Views views;
  for (int attempt = 0; views.rendered < o.views && attempt < 50 * o.views; ++attempt) {
    const double depth = poses.Uniform(0.75, 1.4);
    const double u = poses.Uniform(0.15, 0.85) * CameraConfig::kWidthPx,
                 v = poses.Uniform(0.15, 0.85) * CameraConfig::kHeightPx;
    const cv::Vec3d aim =
        depth * cv::Vec3d((u - truth.K(0, 2)) / truth.K(0, 0), (v - truth.K(1, 2)) / truth.K(1, 1), 1.0);
    const cv::Matx33d R = Rotation(poses.Uniform(-0.6, 0.6), poses.Uniform(-0.6, 0.6), poses.Uniform(-0.25, 0.25));
    const cv::Vec3d t = aim - R * centre;
    bool inside = true;
    for (const cv::Point3f& p : object) {
      const cv::Vec3d c = R * cv::Vec3d(p.x, p.y, p.z) + t;
      const cv::Point2d d = truth.Distort({c[0] / c[2], c[1] / c[2]});
      const double pu = truth.K(0, 0) * d.x + truth.K(0, 2), pv = truth.K(1, 1) * d.y + truth.K(1, 2);
      inside = inside && c[2] > 0.2 && pu > 12 && pv > 12 && pu < CameraConfig::kWidthPx - 13 &&
               pv < CameraConfig::kHeightPx - 13;
    }
    if (!inside) continue;
    ++views.rendered;
    const cv::Mat frame =
        sensor.ExposeBoard(o.board, R, t, 0.1 * views.rendered, static_cast<std::uint32_t>(noise.Next()));
    std::vector<cv::Point2f> corners = FindCorners(frame, o.board);
    if (corners.empty()) continue;
    views.object_points.push_back(object);
    views.image_points.push_back(std::move(corners));
  }
  return views;
}

// the rail plane from a board lying in it: corner (i, j) at (x0 + i s, y0 − j s, 0) in
// W, solved by IPPE and refined; into c.R, c.t, and its RMS reprojection error
double LocateRailPlane(CameraSensor& sensor, const Calibration& truth, const CalibrationOptions& o, core::Rng& noise,
                       const cv::Mat& K, const cv::Mat& D, Calibration& c) {
  const cv::Matx33d R_WB(1, 0, 0, 0, -1, 0, 0, 0, -1);
  const cv::Vec3d t_WB(o.plane_board_x_m, o.plane_board_y_m, 0.0);
  const cv::Matx33d R_CB = truth.R * R_WB;
  const cv::Vec3d t_CB = truth.R * t_WB + truth.t;
  const cv::Mat frame = sensor.ExposeBoard(o.board, R_CB, t_CB, 0.0, static_cast<std::uint32_t>(noise.Next()));
  const std::vector<cv::Point2f> corners = FindCorners(frame, o.board);
  if (corners.empty()) throw CalibrationError("the board in the rail plane was not found");
  std::vector<cv::Point3f> world;
  for (const cv::Point3f& p : BoardCorners(o.board))
    world.emplace_back(o.plane_board_x_m + p.x, o.plane_board_y_m - p.y, 0.0f);
  cv::Vec3d rvec, tvec;
  cv::solvePnP(world, corners, K, D, rvec, tvec, false, cv::SOLVEPNP_IPPE);
  cv::solvePnPRefineLM(world, corners, K, D, rvec, tvec,
                       cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-12));
  cv::Rodrigues(rvec, c.R);
  c.t = tvec;
  std::vector<cv::Point2f> reprojected;
  cv::projectPoints(world, rvec, tvec, K, D, reprojected);
  double sum2 = 0;
  for (size_t i = 0; i < corners.size(); ++i) {
    const cv::Point2f e = corners[i] - reprojected[i];
    sum2 += e.dot(e);
  }
  return std::sqrt(sum2 / static_cast<double>(corners.size()));
}

}  // namespace

CalibrationResult CalibrateWithCheckerboard(const CameraConfig& camera, const LightConfig& light,
                                            const rig::Bodies& bench, const CalibrationOptions& o) {
  core::Rng noise(o.seed, "calibrate/noise");
  CameraSensor sensor(camera, light, bench, NormalTable(noise));
  const Calibration truth = Calibration::Ideal(camera);  // only to keep the board in view
  const Views views = TakeViews(sensor, truth, o, noise);
  if (views.rendered < 10) {
    // 50 poses tried for each view asked for
    const double w_m = (o.board.cols + 1) * o.board.square_m, h_m = (o.board.rows + 1) * o.board.square_m;
    char what[256];
    std::snprintf(what, sizeof what,
                  "the board (%.3g × %.3g m) fits in the view in %d of the %d poses tried at 0.75 to 1.4 m from the "
                  "camera: too few to calibrate; use a smaller board (checkerboard.square_m, cols, rows)",
                  w_m, h_m, views.rendered, 50 * o.views);
    throw CalibrationError(what);
  }
  CalibrationResult r;
  r.views_rendered = views.rendered;
  r.views_used = static_cast<int>(views.image_points.size());
  if (r.views_used < 10)
    throw CalibrationError("the board was found in " + std::to_string(r.views_used) + " of " +
                           std::to_string(r.views_rendered) + " views: too few to calibrate");
  cv::Mat K, D;
  std::vector<cv::Mat> rvecs, tvecs;
  r.rms_px = cv::calibrateCamera(views.object_points, views.image_points,
                                 cv::Size(CameraConfig::kWidthPx, CameraConfig::kHeightPx), K, D, rvecs, tvecs, 0,
                                 cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 200, 1e-12));
  Calibration& c = r.calibration;
  c.K = cv::Matx33d(K);
  for (int i = 0; i < 5; ++i) c.D[i] = D.at<double>(i);
  r.plane_rms_px = LocateRailPlane(sensor, truth, o, noise, K, D, c);
  return r;
}

std::string CalibrationYaml(const CalibrationResult& r, const CalibrationOptions& o) {
  cv::FileStorage fs(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  const Calibration& c = r.calibration;
  fs.writeComment("written by twin calibrate: checkerboard views through the scene's optics and sensor");
  fs << "image_width" << c.width_px << "image_height" << c.height_px;
  fs << "camera_matrix" << cv::Mat(c.K);
  fs << "distortion_coefficients" << cv::Mat(cv::Matx<double, 1, 5>(c.D.val));
  fs.writeComment("the rail plane (world z = 0) in the camera: p_C = R p_W + t, metres");
  fs << "plane_rotation" << cv::Mat(c.R);
  fs << "plane_translation" << cv::Mat(c.t);
  fs << "rms_reprojection_error_px" << r.rms_px;
  fs << "plane_rms_reprojection_error_px" << r.plane_rms_px;
  fs << "views_used" << r.views_used << "views_rendered" << r.views_rendered;
  fs << "board_cols" << o.board.cols << "board_rows" << o.board.rows << "board_square_m" << o.board.square_m;
  return fs.releaseAndGetString();
}

}  // namespace twin::vision
