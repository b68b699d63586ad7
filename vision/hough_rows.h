// The standard Hough transform of cv::HoughLines (ρ step 1 px, θ step π/360) over some of
// its angle rows only: the lines whose angle row lies in the given bands, with the ρ, θ
// and votes, the bits and the order (votes, then accumulator index) that one
// cv::HoughLines call over all 360 rows gives them. The estimator (estimator.h) knows
// from the last frame which rod angles it can accept; voting (and zeroing and scanning
// the accumulator) only in the rows that can hold them is about a quarter of the work
// while tracking the shipped bench (92 of 360 rows).
//
// Each band is one cv::HoughLines call with min_theta/max_theta over the band and the
// row on either side (the neighbours its local-maximum test reads). OpenCV 4.6 builds
// its angle table by adding the step in float from min_theta (createTrigTable), so the
// band starts on the full table's float angle for its first row, not on row · step, and
// the θ it reports (min_theta + n · step, in float) is recomputed as the full call's
// (0 + row · step).
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace twin::vision {

inline constexpr int kHoughRows = 360;  // θ ∈ [0, π) in steps of π/360
inline constexpr double kHoughStepRad = CV_PI / kHoughRows;

// angle rows first..last of the full table, 0 ≤ first ≤ last < kHoughRows
struct HoughRows {
  int first = 0, last = kHoughRows - 1;
};

// the angle OpenCV's full table votes with in row n (float sums of the step from 0)
float HoughVotingAngle(int row);

// the angle row of a line's normal angle φ (any real φ; lines at φ and φ + π are one)
int HoughRowOf(double phi_rad);

// cv::HoughLines(edges, lines, 1, kHoughStepRad, threshold)'s (ρ, θ, votes) whose row is
// in one of `bands` (which must not overlap), in that call's order
std::vector<cv::Vec3f> HoughLinesInRows(const cv::Mat& edges, int threshold, const std::vector<HoughRows>& bands);

}  // namespace twin::vision
