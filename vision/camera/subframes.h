// What the sub-frames' scheduling (camera_sensor.cpp) and the image formation
// (camera_image.cpp) share: each sub-frame's sub-pixel jitter, which also antialiases
// edges, and a drawn box as an OpenCV rectangle.
#pragma once

#include <opencv2/core.hpp>
#include <utility>

#include "vision/render/renderer.h"

namespace twin::vision {

// sub-pixel offsets of sample i of n: a rotated grid for up to 4 samples, the Halton
// (2, 3) sequence beyond (both spread evenly over the pixel, centred on it)
inline constexpr double kRotatedGrid[4][2] = {{0.125, 0.375}, {-0.375, 0.125}, {-0.125, -0.375}, {0.375, -0.125}};

inline double Halton(int i, int base) {
  double f = 1.0, r = 0.0;
  for (int k = i; k > 0; k /= base) {
    f /= base;
    r += f * (k % base);
  }
  return r;
}

inline std::pair<double, double> Jitter(int i, int n) {
  if (n == 1) return {0.0, 0.0};
  if (n <= 4) return {kRotatedGrid[i][0], kRotatedGrid[i][1]};
  // centred exactly: the mean offset of the n samples is zero
  double mu = 0, mv = 0;
  for (int k = 1; k <= n; ++k) mu += Halton(k, 2), mv += Halton(k, 3);
  return {Halton(i + 1, 2) - mu / n, Halton(i + 1, 3) - mv / n};
}

inline cv::Rect BoxRect(const Renderer::PixelBox& box) {
  return {box.col0, box.row0, box.col1 - box.col0 + 1, box.row1 - box.row0 + 1};
}

}  // namespace twin::vision
