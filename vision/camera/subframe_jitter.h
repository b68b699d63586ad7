// The camera's sub-pixel jitter of its sub-frames (camera_sensor.h), which also
// antialiases edges: shared by the sub-frames' scheduling and their sum.
#pragma once

#include <utility>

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

}  // namespace twin::vision
