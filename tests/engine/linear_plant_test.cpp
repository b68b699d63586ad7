// The exact LTI plant's exponential: the fixed-size path gives the dynamic path's bits.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <unsupported/Eigen/MatrixFunctions>

#include "engine/plant/linear_plant.h"

namespace twin::engine {
namespace {

bool SameBits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

TEST(LinearPlant, FixedSizeExponentialsGiveTheDynamicBits) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  int compared = 0, unequal = 0;
  for (int dim = 1; dim <= kMaxStackExpDim + 2; ++dim) {
    // norms from 1e-4 to 1e3: every Padé degree (3 to 13) and squarings
    for (double scale : {1e-4, 1e-2, 0.1, 0.5, 1.0, 2.0, 5.0, 30.0, 1e3}) {
      for (int trial = 0; trial < 20; ++trial) {
        Eigen::MatrixXd Mh(dim, dim);
        for (double& m : Mh.reshaped()) m = scale * normal(rng);
        Eigen::VectorXd v(dim);
        for (double& x : v) x = normal(rng);
        const Eigen::VectorXd dynamic = Mh.exp() * v;
        Eigen::VectorXd fixed = v;
        ExpTimes(Mh, fixed);
        ++compared;
        if (!SameBits(fixed, dynamic)) {
          ++unequal;
          ADD_FAILURE() << "dim " << dim << ", scale " << scale << ": " << fixed.transpose() << " against "
                        << dynamic.transpose();
        }
      }
    }
  }
  EXPECT_EQ(unequal, 0) << " of " << compared;
}

}  // namespace
}  // namespace twin::engine
