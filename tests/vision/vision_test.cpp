// The virtual camera and the estimator against ground truth.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "vision/camera_sensor.h"
#include "vision/estimator.h"
#include "vision/png_file.h"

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
  const BenchBodies g;
  CameraSensor sensor(cam, LightConfig{}, g, Normals(3));
  Estimator est(Calibration::Ideal(cam), g, EstimatorConfig{});
  ErrorStats s;
  int n = 0;
  std::mt19937 gen(5);
  for (int i = 0; i < 13; ++i) {
    for (int j = 0; j < 13; ++j) {
      const BenchPose p{-0.45 + 0.9 * i / 12.0, -0.3 + 0.6 * j / 12.0};
      const std::vector<BenchPose> poses(sensor.SubframeOffsets().size(), p);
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
  const BenchBodies g;
  CameraSensor sensor(cam, LightConfig{}, g, Normals(4));
  Estimator est(Calibration::Ideal(cam), g, EstimatorConfig{});
  for (int k = 0; k < 40; ++k) {
    const BenchPose p{0.2 * std::sin(0.1 * k), 0.25 * std::sin(0.15 * k)};
    const auto d = est.Estimate(sensor.Expose(std::vector<BenchPose>(4, p), 0.0, 1000 * k));
    ASSERT_TRUE(d.has_value()) << k;
    EXPECT_NEAR(d->theta_rad, p.pendulum_angle_rad, 0.003) << k;
  }
}

TEST(Estimator, FramesWithoutTheBenchGiveNoEstimate) {
  CameraConfig cam;
  Estimator est(Calibration::Ideal(cam), BenchBodies{}, EstimatorConfig{});
  const cv::Mat blank(CameraConfig::kHeightPx, CameraConfig::kWidthPx, CV_8UC1, cv::Scalar(128));
  EXPECT_FALSE(est.Estimate(blank).has_value());
  // the cart there, the rod out of the expected range: no angle is invented
  CameraSensor sensor(cam, LightConfig{}, BenchBodies{}, Normals(1));
  const auto d = est.Estimate(sensor.Expose(std::vector<BenchPose>(4, BenchPose{0.0, 1.5}), 0.0, 0));
  EXPECT_FALSE(d.has_value());
}

TEST(Renderer, SameSceneSameImageOnOneMachine) {
  CameraConfig cam;
  Renderer a(cam, BenchBodies{});
  const std::vector<float> first = a.Render({0.1, 0.2});
  const std::vector<float> again = a.Render({0.1, 0.2});
  Renderer b(cam, BenchBodies{});
  EXPECT_EQ(first, again);
  EXPECT_EQ(first, b.Render({0.1, 0.2}));
  EXPECT_NE(first, b.Render({0.1, 0.21}));
}

TEST(Renderer, BodiesAppearWhereTheCameraModelProjectsThem) {
  CameraConfig cam;
  cam.distortion.assign(5, 0.0);  // the renderer's own pinhole image
  const Calibration pinhole = Calibration::Ideal(cam);
  Renderer r(cam, BenchBodies{});
  const BenchPose p{-0.2, 0.1};
  const std::vector<float>& img = r.Render(p);
  auto at = [&](const cv::Vec3d& w) {
    const Pixel px = pinhole.Project(w);
    return img[static_cast<size_t>(std::lround(px.v)) * CameraConfig::kWidthPx +
               static_cast<size_t>(std::lround(px.u))];
  };
  // rod midpoint is dark, a point beside it is wall
  const double rod_r = BenchBodies{}.rod.diameter_m / 2;
  EXPECT_LT(at({-0.2 - 0.25 * std::sin(0.1), 0.25 * std::cos(0.1), 2 * rod_r}), 0.15f);
  EXPECT_GT(at({-0.2 - 0.25 * std::sin(0.1) + 0.05, 0.25 * std::cos(0.1), 0}), 0.55f);
  // the cart's front and top faces as Lambert's law lights them:
  // I = ρ (a + (1 − a) cos i (d0 / d)²), ρ = 0.24
  const LightConfig light;
  const cv::Vec3d lamp(light.position_m.data());
  auto lambert = [&](const cv::Vec3d& p, const cv::Vec3d& n) {
    const cv::Vec3d to_lamp = lamp - p;
    const double d = cv::norm(to_lamp), cos_i = std::max(0.0, n.dot(to_lamp) / d);
    return 0.24 * (light.ambient + (1 - light.ambient) * cos_i * lamp.dot(lamp) / (d * d));
  };
  const cv::Vec3d front(-0.2 + 0.03, -0.03, 0), top(-0.2 + 0.03, 0.01, -0.03);
  EXPECT_NEAR(at(front), lambert(front, {0, 0, 1}), 0.01);
  EXPECT_NEAR(at(top), lambert(top, {0, 1, 0}), 0.01);
  EXPECT_GT(std::abs(lambert(front, {0, 0, 1}) - lambert(top, {0, 1, 0})), 0.02);  // the faces differ
}

// The renderer draws the bench description it is given: a body's reflectance scales
// its pixels, and a wall texture's grey levels are the wall's reflectance.
TEST(Renderer, DrawsTheBenchDescriptionsReflectancesAndWallTexture) {
  CameraConfig cam;
  cam.distortion.assign(5, 0.0);
  const Calibration pinhole = Calibration::Ideal(cam);
  auto at = [&](const std::vector<float>& img, const cv::Vec3d& w) {
    const Pixel px = pinhole.Project(w);
    return img[static_cast<size_t>(std::lround(px.v)) * CameraConfig::kWidthPx +
               static_cast<size_t>(std::lround(px.u))];
  };
  BenchBodies plain, bright;
  bright.cart.reflectance = 2 * plain.cart.reflectance;
  const cv::Vec3d cart_front(0.03, -0.03, 0);
  const float dim_px = at(Renderer(cam, plain).Render({0, 0}), cart_front);
  const float bright_px = at(Renderer(cam, bright).Render({0, 0}), cart_front);
  EXPECT_NEAR(bright_px / dim_px, 2.0, 0.03);
  // an image 8 × 2 px, grey 50 on its left half and 200 on the right, 2 m wide on the
  // wall from x = 0: x in [0, 1) m sees 50 / 255, x in [-1, 0) m (the tile before) 200 / 255
  const std::string file = (std::filesystem::temp_directory_path() / "twin-wall-texture-test.png").string();
  cv::Mat image(2, 8, CV_8U, cv::Scalar(50));
  image.colRange(4, 8).setTo(200);
  ASSERT_TRUE(cv::imwrite(file, image));
  BenchBodies textured;
  textured.wall.texture = core::WallTexture{file, 2.0, 0.5};
  const std::vector<float> with = Renderer(cam, textured).Render({0, 0});
  const std::vector<float> without = Renderer(cam, plain).Render({0, 0});
  for (const auto& [x, grey] : {std::pair{0.5, 50.0}, {-0.5, 200.0}}) {
    const cv::Vec3d wall(x, 0.3, plain.wall.z_m);
    // the lit colour is the same: the ratio is the reflectance's
    EXPECT_NEAR(at(with, wall) / at(without, wall), grey / 255 / plain.wall.reflectance, 0.03) << "x = " << x;
  }
  std::filesystem::remove(file);
  EXPECT_THROW(ReadReflectanceImage(file), RenderError);
}

// libpng, set up as OpenCV's decoder is, reads every kind of PNG to the same grey
// pixels as cv::imread(IMREAD_GRAYSCALE), and what EncodePng writes OpenCV reads back
TEST(PngFile, ReadsAndWritesTheSamePixelsAsOpenCv) {
  const std::string file = (std::filesystem::temp_directory_path() / "twin-png-test.png").string();
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> byte(0, 255), word(0, 65535);
  auto random_image = [&](int type) {
    cv::Mat m(37, 53, type);
    for (int r = 0; r < m.rows; ++r) {
      for (int c = 0; c < m.cols * m.channels(); ++c) {
        if (m.depth() == CV_8U)
          m.ptr<uchar>(r)[c] = static_cast<uchar>(byte(rng));
        else
          m.ptr<ushort>(r)[c] = static_cast<ushort>(word(rng));
      }
    }
    return m;
  };
  for (int type : {CV_8UC1, CV_16UC1, CV_8UC3, CV_8UC4, CV_16UC3}) {
    ASSERT_TRUE(cv::imwrite(file, random_image(type)));
    std::string error;
    const cv::Mat ours = ReadPngGray(file, &error);
    const cv::Mat theirs = cv::imread(file, cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(ours.empty()) << error;
    ASSERT_EQ(ours.size(), theirs.size());
    EXPECT_EQ(cv::norm(ours, theirs, cv::NORM_INF), 0.0) << "type " << type;
  }
  // the shipped lab wall (RGBA)
  const std::string wall = std::string(TWIN_SOURCE_DIR) + "/assets/textures/lab_wall.png";
  std::string error;
  EXPECT_EQ(cv::norm(ReadPngGray(wall, &error), cv::imread(wall, cv::IMREAD_GRAYSCALE), cv::NORM_INF), 0.0);
  for (int type : {CV_8UC1, CV_8UC3}) {
    const cv::Mat image = random_image(type);
    const std::vector<unsigned char> png = EncodePng(image);
    const cv::Mat back = cv::imdecode(png, cv::IMREAD_UNCHANGED);
    ASSERT_EQ(back.type(), image.type());
    EXPECT_EQ(cv::norm(back, image, cv::NORM_INF), 0.0) << "type " << type;
  }
  EXPECT_THROW(EncodePng(random_image(CV_16UC1)), std::invalid_argument);
  // not a PNG, and a PNG cut short
  { std::ofstream(file) << "P5 2 2 255\n...."; }
  EXPECT_TRUE(ReadPngGray(file, &error).empty());
  EXPECT_EQ(error, "no PNG signature");
  const std::vector<unsigned char> png = EncodePng(random_image(CV_8UC1));
  { std::ofstream(file, std::ios::binary).write(reinterpret_cast<const char*>(png.data()), 60); }
  error.clear();
  EXPECT_TRUE(ReadPngGray(file, &error).empty());
  EXPECT_FALSE(error.empty());
  std::filesystem::remove(file);
}

TEST(CameraModel, ProjectionRoundTripsThroughTheRailPlane) {
  CameraConfig cam;
  cam.position_m = {0.1, 0.4, 1.3};
  cam.look_at_m = {0.0, 0.1, 0.0};                // tilted down and sideways
  const Calibration c = Calibration::Ideal(cam);  // with the lens's distortion
  for (const double z : {0.0, -0.06}) {
    for (double x : {-0.4, 0.0, 0.3})
      for (double y : {-0.05, 0.2, 0.45}) {
        const Pixel px = c.Project({x, y, z});
        std::vector<cv::Point2d> back;
        ASSERT_TRUE(c.PixelsToPlane({{px.u, px.v}}, &back, z));
        EXPECT_NEAR(back[0].x, x, 1e-9);
        EXPECT_NEAR(back[0].y, y, 1e-9);
      }
  }
  // the pinhole: the world origin seen where the look-at ray meets the image
  CameraConfig straight;
  straight.distortion.assign(5, 0.0);
  const Pixel centre = Calibration::Ideal(straight).Project({0.0, 0.2, 0.0});
  EXPECT_NEAR(centre.u, straight.cx_px(), 1e-9);
  EXPECT_NEAR(centre.v, straight.cy_px(), 1e-9);
  EXPECT_NEAR(cam.fx_px(), 0.004 / 5.6e-6, 1e-9);
  EXPECT_NEAR(cam.transfer_s(), 659.0 * 494 * 8 / 1e9, 1e-15);  // GigE: 2.6 ms
  CameraConfig bad;
  bad.look_at_m = bad.position_m;
  EXPECT_THROW(LookAt(bad), std::invalid_argument);
}

}  // namespace
}  // namespace twin::vision
