// Standard normal draws for the camera's temporal noise in tests (the engine draws its
// own from its random streams); a table longer than a frame by default.
#pragma once

#include <random>
#include <vector>

namespace twin::vision::testing {

inline std::vector<float> Normals(unsigned seed, size_t n = 1u << 19) {
  std::mt19937 gen(seed);
  std::normal_distribution<float> d(0, 1);
  std::vector<float> t(n);
  for (float& x : t) x = d(gen);
  return t;
}

}  // namespace twin::vision::testing
