// The Hough transform of the lines near a point against cv::HoughLines over everything.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <random>

#include "vision/camera/camera_sensor.h"
#include "vision/estimate/hough_near.h"

#include "normals.h"

namespace twin::vision {
namespace {

bool InBands(const cv::Vec3f& l, const std::vector<HoughRows>& bands) {
  const int row = static_cast<int>(std::lround(l[1] / static_cast<float>(kHoughStepRad)));
  for (const HoughRows& b : bands)
    if (row >= b.first && row <= b.last) return true;
  return false;
}

bool SameBits(const cv::Vec3f& a, const cv::Vec3f& b) { return std::memcmp(&a, &b, sizeof(cv::Vec3f)) == 0; }

// HoughLinesNear's lines are lines of the full transform in its order, and those that
// pass near p are exactly the full transform's that do, in its rows; counts them
void ExpectSame(const cv::Mat& edges, int threshold, const std::vector<HoughRows>& bands, cv::Point2d p, double reach,
                int* compared) {
  std::vector<cv::Vec3f> full;
  cv::HoughLines(edges, full, 1.0, kHoughStepRad, threshold);
  const std::vector<cv::Vec3f> got = HoughLinesNear(edges, threshold, bands, p, reach);
  // a subsequence of the full transform's lines in its rows
  size_t at = 0;
  for (const cv::Vec3f& l : got) {
    while (at < full.size() && !SameBits(full[at], l)) ++at;
    ASSERT_LT(at, full.size()) << "line " << l << " is not the full transform's (or out of its order), bands from row "
                               << bands.front().first << ", p " << p;
    EXPECT_TRUE(InBands(l, bands)) << l;
    ++at;
  }
  std::vector<cv::Vec3f> want, near;
  for (const cv::Vec3f& l : full)
    if (InBands(l, bands) && HoughLinePasses(l, p, reach)) want.push_back(l);
  for (const cv::Vec3f& l : got)
    if (HoughLinePasses(l, p, reach)) near.push_back(l);
  ASSERT_EQ(near.size(), want.size()) << "bands from row " << bands.front().first << ", p " << p;
  for (size_t i = 0; i < near.size(); ++i) EXPECT_TRUE(SameBits(near[i], want[i])) << near[i] << " against " << want[i];
  *compared += static_cast<int>(want.size());
}

std::vector<std::vector<HoughRows>> SomeBands(std::mt19937& rng) {
  std::vector<std::vector<HoughRows>> bands = {
      {{0, 359}}, {{0, 0}}, {{359, 359}}, {{0, 40}}, {{320, 359}}, {{0, 45}, {315, 359}}, {{150, 210}}};
  std::uniform_int_distribution<int> row(0, kHoughRows - 1);
  for (int i = 0; i < 8; ++i) {
    int a = row(rng), b = row(rng);
    if (a > b) std::swap(a, b);
    bands.push_back({{a, b}});
  }
  return bands;
}

TEST(HoughNear, TheLinesNearAPointAreTheFullTransformsBitForBit) {
  std::mt19937 rng(3);
  int compared = 0;
  // synthetic edge maps: scattered points and straight segments, many of them through
  // one point, at a low threshold so that many lines compete
  for (int image = 0; image < 6; ++image) {
    cv::Mat edges = cv::Mat::zeros(180 + 20 * image, 150 + 30 * image, CV_8UC1);
    std::uniform_int_distribution<int> u(0, edges.cols - 1), v(0, edges.rows - 1);
    const cv::Point hub(u(rng), v(rng));
    for (int i = 0; i < 300; ++i) edges.at<std::uint8_t>(v(rng), u(rng)) = 255;
    for (int i = 0; i < 8; ++i) cv::line(edges, hub, {u(rng), v(rng)}, 255, 1);
    for (int i = 0; i < 4; ++i) cv::line(edges, {u(rng), v(rng)}, {u(rng), v(rng)}, 255, 1);
    for (const auto& bands : SomeBands(rng)) {
      for (const double reach : {0.0, 3.5, 10.0, 40.0})
        ExpectSame(edges, 12, bands, cv::Point2d(hub.x + 0.3, hub.y - 0.2), reach, &compared);
    }
  }
  // the estimator's case: Canny of rendered frames of the rod at several angles, the
  // point the pivot
  CameraSensor sensor(CameraConfig{}, LightConfig{}, rig::Bodies{}, testing::Normals(5));
  for (int i = 0; i < 4; ++i) {
    const double theta = -0.3 + 0.2 * i;
    const cv::Mat frame = sensor.Expose({{0.02 * i, theta}}, 0.02 * i, 1000u * i);
    const cv::Rect roi(150, 40, 360, 300);
    cv::Mat edges;
    cv::Canny(frame(roi), edges, 30, 90, 3, true);
    const Pixel pivot = Calibration::Ideal(CameraConfig{}).Project({0.02 * i, 0.0, 0.0});
    for (const auto& bands : SomeBands(rng))
      ExpectSame(edges, 30, bands, cv::Point2d(pivot.u - roi.x, pivot.v - roi.y), 10.0, &compared);
  }
  EXPECT_GT(compared, 1000);
}

TEST(HoughNear, RowsOfAnglesAndBadBands) {
  EXPECT_EQ(HoughRowOf(0.0), 0);
  EXPECT_EQ(HoughRowOf(CV_PI), 0);
  EXPECT_EQ(HoughRowOf(-kHoughStepRad), kHoughRows - 1);
  EXPECT_EQ(HoughRowOf(CV_PI / 2 + 0.4 * kHoughStepRad), 180);
  EXPECT_EQ(HoughRowAngle(0), 0.0);
  EXPECT_NEAR(HoughRowAngle(180), CV_PI / 2, 1e-6);
  const cv::Mat none = cv::Mat::zeros(8, 8, CV_8UC1);
  EXPECT_THROW(HoughLinesNear(none, 1, {{10, 5}}, {4, 4}, 2), std::invalid_argument);
  EXPECT_THROW(HoughLinesNear(none, 1, {{0, 10}, {10, 12}}, {4, 4}, 2), std::invalid_argument);
}

}  // namespace
}  // namespace twin::vision
