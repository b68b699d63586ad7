// Distortion, rendering and calibration against OpenCV: rendered checkerboard corners
// against cv::projectPoints, calibration from rendered views against the true camera,
// a plumb line, and the calibration file the estimator reads.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "vision/calibrate/checkerboard_calibration.h"
#include "vision/estimate/estimator.h"

#include "normals.h"

namespace twin::vision {
namespace {

using testing::Normals;

struct BoardView {
  cv::Matx33d R;
  cv::Vec3d t;
};

struct CornerErrors {
  double rms_px = 0, max_px = 0;
  cv::Point2d mean_px;  // a convention error (half a pixel, the coefficients' order) shows here
};

// corner errors of a rendered view against cv::projectPoints with the true K and D
CornerErrors CornerErrorsPx(const CameraConfig& cam, const BoardView& view, const CheckerboardTarget& board) {
  CameraSensor sensor(cam, LightConfig{}, rig::Bodies{}, Normals(3));
  const cv::Mat frame = sensor.ExposeBoard(board, view.R, view.t, 0.0, 99);
  const std::vector<cv::Point2f> found = FindCorners(frame, board);
  EXPECT_EQ(found.size(), static_cast<size_t>(board.cols * board.rows));
  if (found.empty()) return {1e9, 1e9, {1e9, 1e9}};
  const Calibration truth = Calibration::Ideal(cam);
  cv::Vec3d rvec;
  cv::Rodrigues(view.R, rvec);
  std::vector<cv::Point2f> projected;
  cv::projectPoints(BoardCorners(board), rvec, view.t, truth.K, truth.D, projected);
  CornerErrors r;
  double sum2 = 0;
  for (size_t i = 0; i < found.size(); ++i) {
    const cv::Point2d e(found[i].x - projected[i].x, found[i].y - projected[i].y);
    sum2 += e.dot(e);
    r.max_px = std::max(r.max_px, cv::norm(e));
    r.mean_px += e / static_cast<double>(found.size());
  }
  r.rms_px = std::sqrt(sum2 / found.size());
  return r;
}

BoardView Tilted() {
  cv::Matx33d R;
  cv::Rodrigues(cv::Vec3d(0.35, -0.3, 0.1), R);
  return {R, cv::Vec3d(-0.3, -0.2, 1.0)};
}

// The corners' mean error shows no convention error (a half pixel, the coefficients'
// order) and their spread is within 0.05 px RMS (0.040 px here, the largest single
// corner's error 0.12 px).
TEST(Distortion, RenderedCornersMatchProjectPoints) {
  const CheckerboardTarget board;
  for (const bool noise : {false, true}) {
    CameraConfig cam;
    cam.sensor.noise = noise;
    const CornerErrors e = CornerErrorsPx(cam, Tilted(), board);
    std::cout << (noise ? "with" : "without") << " sensor noise: corner error RMS " << e.rms_px << " px, max "
              << e.max_px << " px, mean " << e.mean_px << " px\n";
    EXPECT_LE(e.rms_px, 0.05);
    EXPECT_LE(cv::norm(e.mean_px), 0.01);
  }
}

TEST(Distortion, TheDistortionIsInTheImage) {
  // the same view without distortion in the render: its corners are far from the distorted projection
  const CheckerboardTarget board;
  CameraConfig straight;
  straight.distortion.assign(5, 0.0);
  CameraConfig bent;
  CameraSensor sensor(straight, LightConfig{}, rig::Bodies{}, Normals(3));
  const std::vector<cv::Point2f> found = FindCorners(sensor.ExposeBoard(board, Tilted().R, Tilted().t, 0.0, 1), board);
  ASSERT_FALSE(found.empty());
  cv::Vec3d rvec;
  cv::Rodrigues(Tilted().R, rvec);
  std::vector<cv::Point2f> projected;
  const Calibration truth = Calibration::Ideal(bent);
  cv::projectPoints(BoardCorners(board), rvec, Tilted().t, truth.K, truth.D, projected);
  double worst = 0;
  for (size_t i = 0; i < found.size(); ++i) worst = std::max(worst, cv::norm(found[i] - projected[i]));
  EXPECT_GT(worst, 3.0);
}

TEST(Distortion, PlumbLineCurvesAsK1PredictsAndIsStraightUndistorted) {
  // a board near the top of the image: its top row of corners is a straight world line
  const CheckerboardTarget board{13, 3, 0.06};
  CameraConfig cam;
  cam.sensor.noise = false;
  const BoardView view{cv::Matx33d::eye(), cv::Vec3d(-0.36, -0.29, 1.0)};
  CameraSensor sensor(cam, LightConfig{}, rig::Bodies{}, Normals(3));
  const std::vector<cv::Point2f> found = FindCorners(sensor.ExposeBoard(board, view.R, view.t, 0.0, 1), board);
  ASSERT_EQ(found.size(), 39u);
  const std::vector<cv::Point2f> row(found.begin(), found.begin() + 13);
  const Calibration truth = Calibration::Ideal(cam);
  std::vector<cv::Point2f> projected;
  const std::vector<cv::Point3f> corners = BoardCorners(board);
  cv::projectPoints(std::vector<cv::Point3f>(corners.begin(), corners.begin() + 13), cv::Vec3d(0, 0, 0), view.t,
                    truth.K, truth.D, projected);
  // sagitta: the middle corner's distance from the chord between the end corners
  auto sagitta = [](const std::vector<cv::Point2f>& p) {
    const cv::Point2f a = p.front(), b = p.back(), m = p[p.size() / 2];
    const cv::Point2f d = (b - a) / cv::norm(b - a);
    return (m - a).x * d.y - (m - a).y * d.x;
  };
  std::cout << "plumb line: sagitta " << sagitta(row) << " px found, " << sagitta(projected) << " px predicted\n";
  EXPECT_GT(std::abs(sagitta(projected)), 2.5);  // barrel distortion bends it visibly
  EXPECT_NEAR(sagitta(row), sagitta(projected), 0.1);
  // undistorted (to pixels of the pinhole camera), the row is straight
  std::vector<cv::Point2f> straight;
  cv::undistortPoints(row, straight, truth.K, truth.D, cv::noArray(), truth.K,
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-12));
  cv::Vec4f line;
  cv::fitLine(straight, line, cv::DIST_L2, 0, 1e-6, 1e-6);
  double worst = 0;
  for (const cv::Point2f& p : straight)
    worst = std::max(worst, std::abs(static_cast<double>((p.x - line[2]) * line[1] - (p.y - line[3]) * line[0])));
  std::cout << "plumb line undistorted: largest distance from the fitted line " << worst << " px\n";
  EXPECT_LE(worst, 0.05);
}

TEST(Calibrate, RecoversTheCameraAndTheRailPlane) {
  const CameraConfig cam;  // with sensor noise
  const CalibrationOptions options;
  const CalibrationResult r = CalibrateWithCheckerboard(cam, LightConfig{}, rig::Bodies{}, options);
  const Calibration truth = Calibration::Ideal(cam);
  const Calibration& c = r.calibration;
  std::cout << "views " << r.views_used << "/" << r.views_rendered << ", RMS " << r.rms_px << " px; fx " << c.K(0, 0)
            << " fy " << c.K(1, 1) << " (true " << truth.K(0, 0) << "), cx " << c.K(0, 2) << " cy " << c.K(1, 2)
            << ", k1 " << c.D[0] << " (true " << truth.D[0] << ")\n";
  EXPECT_GE(r.views_used, 20);
  EXPECT_NEAR(c.K(0, 0), truth.K(0, 0), 0.005 * truth.K(0, 0));
  EXPECT_NEAR(c.K(1, 1), truth.K(1, 1), 0.005 * truth.K(1, 1));
  EXPECT_NEAR(c.K(0, 2), truth.K(0, 2), 2.0);
  EXPECT_NEAR(c.K(1, 2), truth.K(1, 2), 2.0);
  EXPECT_NEAR(c.D[0], truth.D[0], 0.01);
  EXPECT_LT(c.D[0], 0.0);
  EXPECT_LE(r.rms_px, 0.3);
  // the rail plane: the camera centre in W within 1 mm, the rotation within 0.1°
  const cv::Vec3d centre = -(c.R.t() * c.t), true_centre = -(truth.R.t() * truth.t);
  const cv::Matx33d dR = c.R * truth.R.t();
  const double angle_deg = std::acos(std::clamp((cv::trace(dR) - 1.0) / 2.0, -1.0, 1.0)) * 180.0 / M_PI;
  std::cout << "rail plane: camera centre off by " << cv::norm(centre - true_centre) * 1e3 << " mm, rotation by "
            << angle_deg << " deg; plane board RMS " << r.plane_rms_px << " px\n";
  // the plane's pose: its origin (the rail's centre) and its normal, as the estimator uses them
  EXPECT_LE(cv::norm(c.t - truth.t), 1e-3);
  EXPECT_LE(angle_deg, 0.1);
}

TEST(Calibrate, TheFileReadsBackAndBadFilesAreNamed) {
  CalibrationResult r;
  r.calibration = Calibration::Ideal(CameraConfig{});
  r.rms_px = 0.1;
  const auto dir = std::filesystem::temp_directory_path() / "twin-calibration-test";
  std::filesystem::create_directories(dir);
  const std::string file = (dir / "calib.yaml").string();
  std::ofstream(file) << CalibrationYaml(r, CalibrationOptions{});
  const Calibration back = ReadCalibration(file);
  EXPECT_LE(cv::norm(back.K - r.calibration.K), 1e-9);
  EXPECT_LE(cv::norm(back.D - r.calibration.D), 1e-12);
  EXPECT_LE(cv::norm(back.R - r.calibration.R), 1e-12);
  EXPECT_LE(cv::norm(back.t - r.calibration.t), 1e-12);
  auto error = [&](const std::string& text) {
    const std::string bad = (dir / "bad.yaml").string();
    std::ofstream(bad) << text;
    try {
      ReadCalibration(bad);
    } catch (const CalibrationError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string good = CalibrationYaml(r, CalibrationOptions{});
  EXPECT_NE(error("%YAML:1.0\n---\nimage_width: 659\n").find("bad.yaml: camera_matrix: missing"), std::string::npos);
  std::string wrong_size = good;
  wrong_size.replace(wrong_size.find("image_width: 659"), 16, "image_width: 640");
  EXPECT_NE(error(wrong_size).find("is not the camera's 659×494"), std::string::npos);
  EXPECT_NE(error("not: [a yaml").find("bad.yaml"), std::string::npos);
  EXPECT_THROW(ReadCalibration((dir / "missing.yaml").string()), CalibrationError);
  std::filesystem::remove_all(dir);
}

// was: each of these validated and ran with every frame "without a detection"
TEST(Calibrate, WhatCannotBeThisCameraIsRefusedAtItsKey) {
  const auto dir = std::filesystem::temp_directory_path() / "twin-calibration-camera-test";
  std::filesystem::create_directories(dir);
  const std::string file = (dir / "calib.yaml").string();
  auto error = [&](const Calibration& c) {
    CalibrationResult r;
    r.calibration = c;
    std::ofstream(file) << CalibrationYaml(r, CalibrationOptions{});
    try {
      ReadCalibration(file);
    } catch (const CalibrationError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const Calibration good = Calibration::Ideal(CameraConfig{});
  EXPECT_EQ(error(good), "no error");
  auto with = [&](auto change) {
    Calibration c = good;
    change(c);
    return error(c);
  };
  auto rotated = [](double deg) {  // the camera turned about its x axis
    const double a = deg * M_PI / 180;
    return cv::Matx33d(1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a));
  };
  for (const auto& [what, expect] : std::vector<std::pair<std::string, std::string>>{
           {with([](Calibration& c) { c.K(0, 0) = 1e300; }), "camera_matrix: fx and fy must lie in [178.571, 17857.1]"},
           {with([](Calibration& c) { c.K(1, 1) = 1e-300; }), "camera_matrix: fx and fy must lie in"},
           {with([](Calibration& c) { c.K(1, 1) *= 1.2; }), "camera_matrix: fx and fy differ by more than 5 %"},
           {with([](Calibration& c) { c.K(0, 2) = 700; }), "camera_matrix: the principal point (cx, cy) must lie on the sensor"},
           {with([](Calibration& c) { c.D[0] = 1e6; }), "distortion_coefficients: each must lie in [-10, 10]"},
           {with([](Calibration& c) { c.R = c.R * -1.0; }), "plane_rotation: not a rotation matrix"},
           // 1 cm in front of the cart's face, the rail plane 10 cm ahead of it
           {with([&](Calibration& c) { c.t = cv::Vec3d(0, 0.2, 0.01); }), "plane_translation: the camera must be at least 0.05 m in front"},
           {with([&](Calibration& c) { c.R = rotated(85) * c.R, c.t = rotated(85) * c.t; }),
            "plane_rotation: the rail plane is seen 85° from face-on; at most 80°"},
       }) {
    EXPECT_NE(what.find(file + ": " + expect), std::string::npos) << what << "\nexpected: " << expect;
  }
  EXPECT_EQ(with([&](Calibration& c) { c.R = rotated(60) * c.R, c.t = rotated(60) * c.t; }), "no error");
  // a matrix's shape, said as it is
  CalibrationResult r;
  r.calibration = good;
  std::string text = CalibrationYaml(r, CalibrationOptions{});
  const size_t at = text.find("camera_matrix:");
  const size_t end = text.find("distortion_coefficients:");
  std::ofstream(file) << text.substr(0, at) + "camera_matrix: 5\n" + text.substr(end);
  try {
    ReadCalibration(file);
    ADD_FAILURE() << "read";
  } catch (const CalibrationError& e) {
    EXPECT_NE(std::string(e.what()).find("camera_matrix: expected a 3×3 !!opencv-matrix (rows, cols, dt, data), got a number"),
              std::string::npos) << e.what();
  }
  const size_t data = text.find("data:", at);
  std::ofstream(file) << text.substr(0, data) + "data: [ 700., 0., 329. ]\n" + text.substr(end);
  try {
    ReadCalibration(file);
    ADD_FAILURE() << "read";
  } catch (const CalibrationError& e) {
    EXPECT_NE(std::string(e.what()).find("camera_matrix: expected 9 values in data, got 3"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

// was: "found in 0 of 0 views"
TEST(Calibrate, ABoardThatCannotFitTheViewIsSaidToBeTooLarge) {
  CalibrationOptions options;
  options.board.square_m = 1.0;
  try {
    CalibrateWithCheckerboard(CameraConfig{}, LightConfig{}, rig::Bodies{}, options);
    ADD_FAILURE() << "calibrated";
  } catch (const CalibrationError& e) {
    EXPECT_NE(std::string(e.what()).find("the board (10 × 7 m) fits in the view in 0 of the"), std::string::npos)
        << e.what();
  }
}

TEST(Calibrate, TheEstimatorWithTheCalibrationFindsTheBench) {
  const CameraConfig cam;
  const CalibrationResult r = CalibrateWithCheckerboard(cam, LightConfig{}, rig::Bodies{}, CalibrationOptions{});
  CameraSensor sensor(cam, LightConfig{}, rig::Bodies{}, Normals(4));
  Estimator calibrated(r.calibration, rig::Bodies{}, EstimatorConfig{});
  double sum_a = 0, sum_t = 0;
  int n = 0;
  for (int i = 0; i < 7; ++i) {
    for (int j = 0; j < 7; ++j) {
      const rig::Pose p{-0.4 + 0.8 * i / 6.0, -0.25 + 0.5 * j / 6.0};
      calibrated.Reset();
      const auto d = calibrated.Estimate(sensor.Expose(std::vector<rig::Pose>(4, p), 0.0, 1000 * (7 * i + j)));
      ASSERT_TRUE(d) << i << " " << j;
      sum_a += std::pow(d->alpha_m - p.cart_position_m, 2);
      sum_t += std::pow(d->theta_rad - p.pendulum_angle_rad, 2);
      ++n;
    }
  }
  std::cout << "calibrated estimator: cart RMSE " << std::sqrt(sum_a / n) * 1e3 << " mm, angle RMSE "
            << std::sqrt(sum_t / n) << " rad\n";
  EXPECT_LT(std::sqrt(sum_a / n), 2e-3);
  EXPECT_LT(std::sqrt(sum_t / n), 5e-3);
}

}  // namespace
}  // namespace twin::vision
