// The standard Hough transform of cv::HoughLines (ρ step 1 px, θ step π/360, OpenCV 4.6)
// for the lines near one point only: of the angle rows in the given bands, the lines
// that pass within reach_px of the point, with the ρ, θ and votes, the bits and the
// order (votes, then accumulator index) that cv::HoughLines over the whole image gives
// them. The estimator (estimator.h) takes only lines through the pivot at angles near
// the last one; voting only into the accumulator cells such lines occupy (and their
// neighbours, which the local-maximum test reads) is a fraction of the full
// transform's work, whose zeroing and scanning of its (2 (w + h) + 1) × 360 cells alone
// cost more than the votes (README Performance).
//
// It follows OpenCV's HoughLinesStandard step by step: the angle table of float sums
// of the step from 0 (createTrigTable), the votes cvRound(j cos + i sin) in float
// (compiled without contraction into fused multiply-adds, as OpenCV's baseline build
// is), the local-maximum test (greater than the left and previous-row neighbours, not
// less than the right and next-row ones, the table's edges against zeros), the sort by
// votes then index, and the reported ρ = r − (numrho − 1)/2 and θ = 0 + n · step.
// tests/vision/hough_near_test.cpp checks it against cv::HoughLines.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace twin::vision {

inline constexpr int kHoughRows = 360;  // θ ∈ [0, π) in steps of π/360
inline constexpr double kHoughStepRad = CV_PI / kHoughRows;

// angle rows first..last of the table, 0 ≤ first ≤ last < kHoughRows
struct HoughRows {
  int first = 0, last = kHoughRows - 1;
};

// the angle row of a line's normal angle φ (any real φ; lines at φ and φ + π are one)
int HoughRowOf(double phi_rad);

// the angle cv::HoughLines reports for row n
double HoughRowAngle(int row);

// does the line (ρ, θ) pass within reach_px of p: |p.x cos θ + p.y sin θ − ρ| ≤ reach_px
bool HoughLinePasses(const cv::Vec3f& line, cv::Point2d p, double reach_px);

// cv::HoughLines(edges, lines, 1, kHoughStepRad, threshold)'s (ρ, θ, votes) in that
// call's order: all those whose row is in one of `bands` (which must not overlap) and
// that pass within reach_px of p (HoughLinePasses), and perhaps some others of those
// rows just beyond reach_px
std::vector<cv::Vec3f> HoughLinesNear(const cv::Mat& edges, int threshold, const std::vector<HoughRows>& bands,
                                      cv::Point2d p, double reach_px);

}  // namespace twin::vision
