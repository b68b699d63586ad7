// The Hough transform over some angle rows against cv::HoughLines over all of them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <random>

#include "vision/camera_sensor.h"
#include "vision/hough_rows.h"

#include "normals.h"

namespace twin::vision {
namespace {

// the full transform's lines whose row is in the bands, in its order
std::vector<cv::Vec3f> FullInRows(const cv::Mat& edges, int threshold, const std::vector<HoughRows>& bands) {
  std::vector<cv::Vec3f> all, kept;
  cv::HoughLines(edges, all, 1.0, kHoughStepRad, threshold);
  for (const cv::Vec3f& l : all) {
    const int row = static_cast<int>(std::lround(l[1] / static_cast<float>(kHoughStepRad)));
    for (const HoughRows& b : bands)
      if (row >= b.first && row <= b.last) kept.push_back(l);
  }
  return kept;
}

// same lines, same order, same bits; counts the lines compared
void ExpectSame(const cv::Mat& edges, int threshold, const std::vector<HoughRows>& bands, int* compared) {
  const std::vector<cv::Vec3f> want = FullInRows(edges, threshold, bands);
  const std::vector<cv::Vec3f> got = HoughLinesInRows(edges, threshold, bands);
  ASSERT_EQ(got.size(), want.size()) << "bands from row " << bands.front().first;
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(std::memcmp(&got[i], &want[i], sizeof(cv::Vec3f)), 0)
        << "line " << i << ": " << got[i] << " against " << want[i] << ", bands from row " << bands.front().first;
  }
  *compared += static_cast<int>(got.size());
}

std::vector<std::vector<HoughRows>> SomeBands(std::mt19937& rng) {
  std::vector<std::vector<HoughRows>> bands = {
      {{0, 359}}, {{0, 0}}, {{359, 359}}, {{0, 40}}, {{320, 359}}, {{0, 45}, {315, 359}}, {{150, 210}}};
  std::uniform_int_distribution<int> row(0, kHoughRows - 1);
  for (int i = 0; i < 12; ++i) {
    int a = row(rng), b = row(rng);
    if (a > b) std::swap(a, b);
    bands.push_back({{a, b}});
  }
  return bands;
}

TEST(HoughRows, BandsGiveTheFullTransformsLinesBitForBit) {
  std::mt19937 rng(3);
  int compared = 0;
  // synthetic edge maps: scattered points and straight segments
  for (int image = 0; image < 6; ++image) {
    cv::Mat edges = cv::Mat::zeros(180 + 20 * image, 150 + 30 * image, CV_8UC1);
    std::uniform_int_distribution<int> u(0, edges.cols - 1), v(0, edges.rows - 1);
    for (int i = 0; i < 300; ++i) edges.at<std::uint8_t>(v(rng), u(rng)) = 255;
    for (int i = 0; i < 6; ++i) cv::line(edges, {u(rng), v(rng)}, {u(rng), v(rng)}, 255, 1);
    for (const auto& bands : SomeBands(rng)) ExpectSame(edges, 20, bands, &compared);
  }
  // the estimator's case: Canny of rendered frames of the rod at several angles
  CameraSensor sensor(CameraConfig{}, LightConfig{}, BenchBodies{}, testing::Normals(5));
  for (int i = 0; i < 4; ++i) {
    const double theta = -0.3 + 0.2 * i;
    const cv::Mat frame = sensor.Expose({{0.02 * i, theta}}, 0.02 * i, 1000u * i);
    cv::Mat edges;
    cv::Canny(frame(cv::Rect(150, 40, 360, 300)), edges, 30, 90, 3, true);
    for (const auto& bands : SomeBands(rng)) ExpectSame(edges, 30, bands, &compared);
  }
  EXPECT_GT(compared, 2000);
}

TEST(HoughRows, RowsOfAngles) {
  EXPECT_EQ(HoughRowOf(0.0), 0);
  EXPECT_EQ(HoughRowOf(CV_PI), 0);
  EXPECT_EQ(HoughRowOf(-kHoughStepRad), kHoughRows - 1);
  EXPECT_EQ(HoughRowOf(CV_PI / 2 + 0.4 * kHoughStepRad), 180);
  EXPECT_EQ(HoughVotingAngle(0), 0.0f);
  EXPECT_NEAR(HoughVotingAngle(180), CV_PI / 2, 1e-5);
  EXPECT_THROW(HoughLinesInRows(cv::Mat::zeros(8, 8, CV_8UC1), 1, {{10, 5}}), std::invalid_argument);
}

}  // namespace
}  // namespace twin::vision
