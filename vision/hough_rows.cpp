#include "vision/hough_rows.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace twin::vision {
namespace {

// HoughLinesStandard's θ step: HoughLines takes a double, its worker a float
const float kStepF = static_cast<float>(kHoughStepRad);

const std::array<float, kHoughRows + 1>& VotingAngles() {
  static const std::array<float, kHoughRows + 1> table = [] {
    std::array<float, kHoughRows + 1> a{};
    float ang = 0.0f;
    for (int n = 0; n <= kHoughRows; ++n, ang += kStepF) a[static_cast<size_t>(n)] = ang;
    return a;
  }();
  return table;
}

struct Found {
  cv::Vec3f line;
  int row;
};

}  // namespace

float HoughVotingAngle(int row) { return VotingAngles().at(static_cast<size_t>(row)); }

int HoughRowOf(double phi_rad) {
  double p = std::fmod(phi_rad, CV_PI);
  if (p < 0) p += CV_PI;
  return std::clamp(static_cast<int>(std::lround(p / kHoughStepRad)), 0, kHoughRows) % kHoughRows;
}

std::vector<cv::Vec3f> HoughLinesInRows(const cv::Mat& edges, int threshold, const std::vector<HoughRows>& bands) {
  std::vector<Found> found;
  for (const HoughRows& band : bands) {
    if (band.first < 0 || band.last >= kHoughRows || band.first > band.last)
      throw std::invalid_argument("HoughLinesInRows: a band outside the table's rows");
    // the band and the rows its local-maximum test compares with (the full table's
    // first and last rows compare with zeros, as a call starting or ending there does)
    const int first = std::max(0, band.first - 1), last = std::min(kHoughRows - 1, band.last + 1);
    const double min_theta = HoughVotingAngle(first);
    // last − first + 1 rows: OpenCV 4.6 makes cvRound((max − min) / step) rows, later
    // versions floor((max − min) / step) + 1; three quarters of a step past the last
    // row is that count for both
    const double max_theta = min_theta + (last - first + 0.75) * static_cast<double>(kStepF);
    std::vector<cv::Vec3f> lines;
    cv::HoughLines(edges, lines, 1.0, kHoughStepRad, threshold, 0, 0, min_theta, max_theta);
    const float first_angle = static_cast<float>(min_theta);
    for (const cv::Vec3f& l : lines) {
      const int row = first + static_cast<int>(std::lround((l[1] - first_angle) / kStepF));
      if (row < band.first || row > band.last) continue;
      // the full call reports static_cast<float>(0.0) + row · step
      found.push_back({{l[0], 0.0f + static_cast<float>(row) * kStepF, l[2]}, row});
    }
  }
  // the full call's order: votes, then the accumulator index (row, then ρ)
  std::sort(found.begin(), found.end(), [](const Found& a, const Found& b) {
    if (a.line[2] != b.line[2]) return a.line[2] > b.line[2];
    if (a.row != b.row) return a.row < b.row;
    return a.line[0] < b.line[0];
  });
  std::vector<cv::Vec3f> out;
  out.reserve(found.size());
  for (const Found& f : found) out.push_back(f.line);
  return out;
}

}  // namespace twin::vision
