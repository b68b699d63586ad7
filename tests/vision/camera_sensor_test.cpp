// The camera sensor's frames: from the pool's rigs and with two renderers the frames of
// one, and the camera model's projection.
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

// the frames of a swing seen by a sensor made for (cam, light, g), flickering light
// so that the sub-frames' weights change from frame to frame
// `ahead`: the first sub-frames handed to DrawAhead before each exposure, at other
// poses than the exposure's where `other_poses`; `halves`: each frame exposed in two
// halves (BeginExposeDeferred, FinishExposure) and then converted whole
// how SwingFrames exposes: each frame at once, in two halves, or in two halves with the
// next frame's first sub-frames drawn ahead between them (as the vision loop does)
enum class Halves { kNone, kTwo, kTwoDrawingAheadBetween };

std::vector<cv::Mat> SwingFrames(const CameraConfig& cam, const LightConfig& light, const rig::Bodies& g,
                                 int render_threads = 1, size_t ahead = 0, bool other_poses = false,
                                 Halves halves = Halves::kNone) {
  CameraSensor sensor(cam, light, g, Normals(4), render_threads);
  std::vector<cv::Mat> frames;
  const size_t n = sensor.SubframeOffsets().size();
  constexpr int kFrames = 6;
  auto poses_of = [&](int k) {
    std::vector<rig::Pose> poses;
    for (size_t i = 0; i < n; ++i) poses.push_back({0.02 * k + 0.001 * i, 0.1 * std::sin(0.7 * k) + 0.002 * i});
    return poses;
  };
  auto draw_ahead = [&](int k) {
    const std::vector<rig::Pose> poses = poses_of(k);
    std::vector<rig::Pose> first(poses.begin(), poses.begin() + static_cast<std::ptrdiff_t>(std::min(ahead, n)));
    if (other_poses)
      for (rig::Pose& p : first) p.pendulum_angle_rad += 0.05;
    sensor.DrawAhead(first);
  };
  for (int k = 0; k < kFrames; ++k) {
    const std::vector<rig::Pose> poses = poses_of(k);
    if (halves != Halves::kTwoDrawingAheadBetween || k == 0) draw_ahead(k);
    if (halves == Halves::kNone) {
      frames.push_back(sensor.Expose(poses, 0.02 * k, 1000u * k));
      continue;
    }
    sensor.BeginExposeDeferred(poses, 0.02 * k, 1000u * k);
    if (halves == Halves::kTwoDrawingAheadBetween && k + 1 < kFrames) draw_ahead(k + 1);
    const cv::Mat frame = sensor.FinishExposure();
    sensor.Convert(cv::Rect(0, 0, frame.cols, frame.rows));
    frames.push_back(frame.clone());
  }
  return frames;
}

bool SameFrames(const std::vector<cv::Mat>& a, const std::vector<cv::Mat>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (cv::norm(a[i], b[i], cv::NORM_INF) != 0) return false;
  return true;
}

TEST(CameraSensor, ARigFromThePoolGivesTheFramesOfANewOne) {
  CameraConfig cam;
  cam.focal_length_mm = 4.02;  // this test's own: no rig of another test matches
  LightConfig light;
  light.flicker = FlickerConfig{50.0, 0.3, 0.4};
  const rig::Bodies g;
  const RigCounts before = CameraSensor::ThreadRigCounts();
  const std::vector<cv::Mat> fresh = SwingFrames(cam, light, g);
  const RigCounts after_first = CameraSensor::ThreadRigCounts();
  EXPECT_EQ(after_first.made, before.made + 1);
  EXPECT_EQ(after_first.reused, before.reused);
  // the rig that drew the swing draws it again, bit for bit
  const std::vector<cv::Mat> again = SwingFrames(cam, light, g);
  EXPECT_EQ(CameraSensor::ThreadRigCounts().reused, before.reused + 1);
  EXPECT_TRUE(SameFrames(fresh, again));
  // any field of the camera, the light or the bodies, and the drawn rail's length,
  // makes a rig of its own
  rig::Bodies grey_rod = g;
  grey_rod.rod.reflectance = 0.5;
  rig::Bodies long_rail = g;
  long_rail.rail_half_length_m += 0.05;
  LightConfig dim = light;
  dim.ambient = 0.3;
  CameraConfig shifted = cam;
  shifted.position_m[0] += 1e-3;
  CameraConfig other_unit = cam;  // the rig holds the sensor's fixed pattern
  other_unit.sensor.pattern_seed += 1;
  const RigCounts before_changes = CameraSensor::ThreadRigCounts();
  EXPECT_FALSE(SameFrames(fresh, SwingFrames(cam, light, grey_rod)));
  EXPECT_FALSE(SameFrames(fresh, SwingFrames(cam, light, long_rail)));
  EXPECT_FALSE(SameFrames(fresh, SwingFrames(cam, dim, g)));
  EXPECT_FALSE(SameFrames(fresh, SwingFrames(shifted, light, g)));
  EXPECT_FALSE(SameFrames(fresh, SwingFrames(other_unit, light, g)));
  EXPECT_EQ(CameraSensor::ThreadRigCounts().made, before_changes.made + 5);
  EXPECT_EQ(CameraSensor::ThreadRigCounts().reused, before_changes.reused);
  // the pool keeps the last two: the first rig is gone
  SwingFrames(cam, light, g);
  EXPECT_EQ(CameraSensor::ThreadRigCounts().made, before_changes.made + 6);
}

// A second renderer (a copy in a process of its own, from the second frame on) drawing
// every other sub-frame gives the same frames bit for bit, with motion blur's four
// sub-frames, with three (the copy draws one) and without blur (none is made), and a
// rig keeps its copy for the next sensor. So does the copy drawing the first sub-frames
// ahead (DrawAhead), and drawing them ahead at other poses than the exposure's (drawn
// again then), and exposing a frame in two halves (the copy drawing between them), also
// with the next frame's first sub-frames drawn ahead between the halves.
TEST(CameraSensor, TwoRenderThreadsGiveTheFramesOfOne) {
  CameraConfig cam;
  cam.focal_length_mm = 4.03;  // this test's own rigs
  LightConfig light;
  light.flicker = FlickerConfig{50.0, 0.3, 0.4};
  const rig::Bodies g;
  for (const int subframes : {4, 3, 1}) {
    CameraConfig c = cam;
    c.subframes = subframes;
    const std::vector<cv::Mat> one = SwingFrames(c, light, g, 1);
    EXPECT_TRUE(SameFrames(one, SwingFrames(c, light, g, 2))) << subframes << " sub-frames";
    EXPECT_TRUE(SameFrames(one, SwingFrames(c, light, g, 2))) << subframes << " sub-frames, the rig's helper again";
    for (size_t ahead = 1; ahead <= static_cast<size_t>(subframes); ++ahead) {
      EXPECT_TRUE(SameFrames(one, SwingFrames(c, light, g, 2, ahead))) << subframes << " sub-frames, " << ahead;
      EXPECT_TRUE(SameFrames(one, SwingFrames(c, light, g, 2, ahead, true))) << subframes << " sub-frames, " << ahead;
      EXPECT_TRUE(SameFrames(one, SwingFrames(c, light, g, 2, ahead, false, Halves::kTwo)))
          << subframes << " sub-frames, " << ahead << ", in halves";
      for (const bool other : {false, true})
        EXPECT_TRUE(SameFrames(one, SwingFrames(c, light, g, 2, ahead, other, Halves::kTwoDrawingAheadBetween)))
            << subframes << " sub-frames, " << ahead << (other ? ", other poses" : "") << ", ahead between halves";
    }
    EXPECT_TRUE(SameFrames(one, SwingFrames(c, light, g, 1, 0, false, Halves::kTwo)))
        << subframes << " sub-frames, halves";
  }
  EXPECT_THROW(CameraSensor(cam, light, g, Normals(4), 3), std::invalid_argument);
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
