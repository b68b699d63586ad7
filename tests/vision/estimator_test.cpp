// The estimator against ground truth through the virtual camera.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "vision/camera/camera_sensor.h"
#include "vision/estimate/estimator.h"
#include "vision/render/mesh.h"
#include "vision/render/png_file.h"

#include "normals.h"

namespace twin::vision {
namespace {

using testing::Normals;

struct ErrorStats {
  double rmse_alpha_m = 0, max_alpha_m = 0, rmse_theta_rad = 0, max_theta_rad = 0;
  int misses = 0;
};

ErrorStats Sweep(bool noise) {
  CameraConfig cam;
  cam.sensor.noise = noise;
  const rig::Bodies g;
  CameraSensor sensor(cam, LightConfig{}, g, Normals(3));
  Estimator est(Calibration::Ideal(cam), g, EstimatorConfig{});
  ErrorStats s;
  int n = 0;
  std::mt19937 gen(5);
  for (int i = 0; i < 13; ++i) {
    for (int j = 0; j < 13; ++j) {
      const rig::Pose p{-0.45 + 0.9 * i / 12.0, -0.3 + 0.6 * j / 12.0};
      const std::vector<rig::Pose> poses(sensor.SubframeOffsets().size(), p);
      est.Reset();
      const auto d = est.Estimate(sensor.Expose(poses, 0.0, gen()));
      if (!d) {
        ++s.misses;
        continue;
      }
      const double ea = d->alpha_m - p.cart_position_m, et = d->theta_rad - p.pendulum_angle_rad;
      s.rmse_alpha_m += ea * ea;
      s.rmse_theta_rad += et * et;
      s.max_alpha_m = std::max(s.max_alpha_m, std::abs(ea));
      s.max_theta_rad = std::max(s.max_theta_rad, std::abs(et));
      ++n;
    }
  }
  s.rmse_alpha_m = std::sqrt(s.rmse_alpha_m / n);
  s.rmse_theta_rad = std::sqrt(s.rmse_theta_rad / n);
  return s;
}

TEST(Estimator, AccuracyAcrossAnglesAndTravel) {
  for (bool noise : {false, true}) {
    const ErrorStats s = Sweep(noise);
    std::cout << (noise ? "with" : "without") << " noise: angle RMSE " << s.rmse_theta_rad << " rad (max "
              << s.max_theta_rad << "), cart RMSE " << s.rmse_alpha_m * 1e3 << " mm (max " << s.max_alpha_m * 1e3
              << "), misses " << s.misses << " of 169\n";
    EXPECT_EQ(s.misses, 0);
    EXPECT_LE(s.rmse_theta_rad, 0.002);
    EXPECT_LE(s.rmse_alpha_m, 0.001);
    EXPECT_LE(s.max_theta_rad, 0.005);
    EXPECT_LE(s.max_alpha_m, 0.003);
  }
}

TEST(Estimator, TracksAMovingRodWithItsRegionOfInterest) {
  CameraConfig cam;
  const rig::Bodies g;
  CameraSensor sensor(cam, LightConfig{}, g, Normals(4));
  Estimator est(Calibration::Ideal(cam), g, EstimatorConfig{});
  for (int k = 0; k < 40; ++k) {
    const rig::Pose p{0.2 * std::sin(0.1 * k), 0.25 * std::sin(0.15 * k)};
    const auto d = est.Estimate(sensor.Expose(std::vector<rig::Pose>(4, p), 0.0, 1000 * k));
    ASSERT_TRUE(d.has_value()) << k;
    EXPECT_NEAR(d->theta_rad, p.pendulum_angle_rad, 0.003) << k;
  }
}

TEST(Estimator, ConvertingOnlyWhatItReadsGivesTheWholeFramesEstimates) {
  // two sensors alike, one converting whole frames, one only what the estimator asks
  // for: the same estimates bit for bit, from the same pixels, and a fraction of them
  CameraConfig cam;
  const rig::Bodies g;
  CameraSensor whole(cam, LightConfig{}, g, Normals(4)), deferred(cam, LightConfig{}, g, Normals(4));
  Estimator a(Calibration::Ideal(cam), g, EstimatorConfig{}), b(Calibration::Ideal(cam), g, EstimatorConfig{});
  size_t asked = 0, total = 0;
  for (int k = 0; k < 40; ++k) {
    const rig::Pose p{0.2 * std::sin(0.1 * k), 0.25 * std::sin(0.15 * k)};
    const std::vector<rig::Pose> poses(4, p);
    if (k == 20) a.Reset(), b.Reset();  // a search over all angles
    const cv::Mat full = whole.Expose(poses, 0.0, 1000 * k);
    const cv::Mat part = deferred.ExposeDeferred(poses, 0.0, 1000 * k);
    cv::Mat read(part.size(), CV_8UC1, cv::Scalar(0));
    const auto da = a.Estimate(full);
    const auto db = b.Estimate(part, [&](const cv::Rect& r) {
      deferred.Convert(r);
      read(r & cv::Rect(0, 0, part.cols, part.rows)).setTo(1);
    });
    ASSERT_TRUE(da && db) << k;
    EXPECT_EQ(da->alpha_m, db->alpha_m) << k;
    EXPECT_EQ(da->theta_rad, db->theta_rad) << k;
    EXPECT_EQ(da->rod_rows, db->rod_rows) << k;
    cv::Mat differ;
    cv::compare(full, part, differ, cv::CMP_NE);
    EXPECT_EQ(cv::countNonZero(differ & read), 0) << k;  // what was asked for is the whole frame's
    asked += static_cast<size_t>(cv::countNonZero(read));
    total += read.total();
    // the rest converts on demand too, to the whole frame
    deferred.Convert(cv::Rect(0, 0, part.cols, part.rows));
    EXPECT_EQ(cv::norm(full, part, cv::NORM_INF), 0.0) << k;
  }
  std::cout << "the estimator asked for " << 100.0 * asked / total << " % of the pixels\n";
  EXPECT_LT(asked, total / 3);
}

// twin runs OpenCV on the calling thread (engine/cli/main.cpp); Canny, which splits its
// region of interest across OpenCV's pool otherwise, gives the same edges either way
TEST(Estimator, OpenCvsThreadsLeaveTheEstimatesAsTheyAre) {
  CameraConfig cam;
  const rig::Bodies g;
  CameraSensor sensor(cam, LightConfig{}, g, Normals(4));
  Estimator pooled(Calibration::Ideal(cam), g, EstimatorConfig{}), alone(Calibration::Ideal(cam), g, EstimatorConfig{});
  // Canny takes as many stripes as CPUs the process may use, up to the pool's threads
  if (cv::getNumberOfCPUs() < 2) GTEST_SKIP() << "one CPU: OpenCV's pool would not split Canny's region";
  const int threads = cv::getNumThreads();
  ASSERT_GT(threads, 1);
  for (int k = 0; k < 40; ++k) {
    const rig::Pose p{0.2 * std::sin(0.1 * k), 0.25 * std::sin(0.15 * k)};
    if (k == 20) pooled.Reset(), alone.Reset();  // a search over all angles
    const cv::Mat frame = sensor.Expose(std::vector<rig::Pose>(4, p), 0.0, 1000 * k);
    cv::setNumThreads(threads);
    const auto a = pooled.Estimate(frame);
    cv::setNumThreads(1);
    const auto b = alone.Estimate(frame);
    ASSERT_TRUE(a && b) << k;
    EXPECT_EQ(a->alpha_m, b->alpha_m) << k;
    EXPECT_EQ(a->theta_rad, b->theta_rad) << k;
    EXPECT_EQ(a->rod_rows, b->rod_rows) << k;
  }
  cv::setNumThreads(threads);
}

TEST(Estimator, FramesWithoutTheBenchGiveNoEstimate) {
  CameraConfig cam;
  Estimator est(Calibration::Ideal(cam), rig::Bodies{}, EstimatorConfig{});
  const cv::Mat blank(CameraConfig::kHeightPx, CameraConfig::kWidthPx, CV_8UC1, cv::Scalar(128));
  EXPECT_FALSE(est.Estimate(blank).has_value());
  // the cart there, the rod out of the expected range: no angle is invented
  CameraSensor sensor(cam, LightConfig{}, rig::Bodies{}, Normals(1));
  const auto d = est.Estimate(sensor.Expose(std::vector<rig::Pose>(4, rig::Pose{0.0, 1.5}), 0.0, 0));
  EXPECT_FALSE(d.has_value());
}

}  // namespace
}  // namespace twin::vision
