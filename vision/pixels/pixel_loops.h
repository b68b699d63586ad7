// The camera's per-pixel loops, over frames of 659 × 494 pixels: the sensor's conversion
// of charge to codes (sensor_model.h, EMVA 1288), the sum of the sub-frames (motion blur,
// camera_sensor.h), the laying of a drawn box on the static layer (renderer.h), the
// undistortion of pixels through the lens (calibration.h), the lens's remap and the
// Hough transform's votes (hough_near.h).
//
// One source, pixel_loops.cpp, is built for three x86-64 levels: the baseline (SSE2),
// x86-64-v3 (AVX2) and x86-64-v4 (AVX-512); Loops() gives the widest this CPU runs.
// Each float operation is one IEEE-rounded operation on every level, none is fused with
// another (the levels are built with -ffp-contract=off), so every level gives the same
// bits; only the vectors' width differs (BM_DigitizeKept, BM_UndistortFrame and
// BM_HoughVotes time each level; docs/performance.md).
//
// The lens's remap of the output pixels the moving bodies reach (camera_sensor.h) is
// cv::remap's bilinear interpolation and the vignetting's product, in one pass.
//
// The Hough transform's votes for one angle take the points 4, 8 or 16 at a time
// (BM_HoughVotes).
//
// This header holds declarations only: the levels' objects must share no inline code.
#pragma once

#include <cstddef>
#include <cstdint>

namespace twin::vision::pixels {

// the conversion's constants for one exposure: the dark charge μ_d (e⁻), the dark
// noise's variance σ_d² (e⁻²), the full well (e⁻), the system gain K (DN/e⁻) and the
// black level (DN), all of the 12-bit code
struct Terms {
  float dark_e, dark2, full_well, k, black;
};

// OpenCV's pinhole and Brown–Conrady lens as calibration.h states it: the camera
// matrix's fx, fy, cx, cy (px) and k1, k2, p1, p2, k3
struct Lens {
  double fx, fy, cx, cy;
  double k1, k2, p1, p2, k3;
};

// Each loop does pixels [0, n) of the arrays it is given; z holds a standard normal per
// pixel (the temporal noise), or is null for a sensor without noise.
struct Table {
  // the charge e_p of pixel p is its mean η_p N_p + μ_d + DSNU_p (photons N, gain η with
  // its PRNU, the offset DSNU), plus √(η_p N_p + μ_d + σ_d²) z_p with noise; its code
  // y = clip(⌊K min(e, full well) + black + ½⌋, 0, 4095); Mono8 is ⌊y / 16⌋
  void (*photons_to_mono8)(std::size_t n, const float* photons, const float* gain, const float* offset, const float* z,
                           Terms t, std::uint8_t* mono8);
  void (*photons_to_y12)(std::size_t n, const float* photons, const float* gain, const float* offset, const float* z,
                         Terms t, std::uint16_t* y12);
  // what of the charge depends on the photons alone: the mean and the σ above
  void (*keep)(std::size_t n, const float* photons, const float* gain, const float* offset, Terms t, float* mean_e,
               float* sigma_e);
  // the same Mono8 codes from the kept mean and σ: e_p = mean_p + σ_p z_p
  void (*kept_to_mono8)(std::size_t n, const float* mean_e, const float* sigma_e, const float* z, Terms t,
                        std::uint8_t* mono8);
  // the same 12-bit codes y (of which Mono8 is ⌊y / 16⌋)
  void (*kept_to_y12)(std::size_t n, const float* mean_e, const float* sigma_e, const float* z, Terms t,
                      std::uint16_t* y12);
  // acc_p += w src_p
  void (*add_weighted)(std::size_t n, const float* src, float w, float* acc);
  // out_p = the red byte of the RGBA pixel rgba_p / 255 where depth_p is below the
  // cleared 0xFFFF (something was drawn there), else under_p
  void (*lay_drawn)(std::size_t n, const std::uint8_t* rgba, const std::uint16_t* depth, const float* under,
                    float* out);
  // the undistorted normalized coordinates (x_p, y_p) of pixels (u_p, v_p), both as
  // interleaved pairs (cv::Point2d's layout): OpenCV 4.6's cv::undistortPoints without R
  // and P, with the criteria COUNT | EPS (max_iterations, eps_px), in its bits. From
  // x'' = (u - cx) / fx, the fixed point x ← (x'' − δ(x)) / (1 + k1 r² + k2 r⁴ + k3 r⁶)
  // (δ the tangential terms), stopped once the point's reprojection error is below
  // eps_px, or given x'' where the radial factor turns negative
  void (*undistort)(std::size_t n, const double* uv, const Lens& lens, int max_iterations, double eps_px, double* xy);
  // out_p = gain_p × the bilinear sample of src (src_w × src_h, rows src_stride floats
  // apart) at the point that xy_p, a_p give in cv::convertMaps' fixed point (CV_16SC2:
  // the integer pixel; CV_16UC1: 32 f_y + f_x, the fractions in 32nds), in
  // cv::remap(INTER_LINEAR, BORDER_REPLICATE)'s and then cv::multiply's bits
  void (*remap_bilinear)(std::size_t n, const std::int16_t* xy, const std::uint16_t* a, const float* src,
                         std::size_t src_stride, int src_w, int src_h, const float* gain, float* out);
  // the Hough transform's votes of points (x_p, y_p) for one angle (hough_near.h): ++votes[k]
  // where k = cvRound(x_p c + y_p s) − first (the float products and their sum rounded to
  // nearest even, as cv::HoughLines computes a cell) lies in [0, width)
  void (*hough_votes)(std::size_t n, const float* xs, const float* ys, float c, float s, int first, int width,
                      int* votes);
};

enum class Level { kBaseline, kX86_64_V3, kX86_64_V4 };
inline constexpr Level kLevels[] = {Level::kBaseline, Level::kX86_64_V3, Level::kX86_64_V4};

const char* Name(Level level);
// whether this CPU (and its operating system) runs code of that level
bool Runs(Level level);
// the loops built for a level; throws std::invalid_argument where this CPU cannot run them
const Table& LoopsOf(Level level);
// the widest level this CPU runs, chosen once
Level Widest();
const Table& Loops();

}  // namespace twin::vision::pixels
