// The exact LTI plant's exponential: the fixed-size path gives the dynamic path's bits,
// and PadeExponential gives Eigen's exp()'s.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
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

// the rows before M's last rows of zeros (±0)
int RowsBeforeZeros(const StackMatrix& M) {
  int r = static_cast<int>(M.rows());
  while (r > 0 && (M.row(r - 1).array() == 0.0).all()) --r;
  return r;
}

// PadeExponential at each level this CPU runs against Eigen's exp(), bit for bit, for
// every size up to the stack's capacity: random matrices of norms from 1e-4 to 1e3 (every
// Padé degree and up to a dozen squarings), with entries that are ±0 (zero signs reach
// the result through the products' +0 starts), small integers (pivots of equal size: the
// first is taken), zero columns (zero pivots) and last rows of zeros (the held rows'
// steps), and the augmented matrices of linear_plant.h times intervals up to 2 s. Where
// the last rows are zero, a zero may have the other sign; every other entry has
// Eigen's bits, infinities included, but that a NaN need only be a NaN: which operand's
// NaN an IEEE sum passes on depends on the order the compiler gives its operands (the
// sanitizers' build gives other NaN signs than the release build)
TEST(LinearPlant, PadeExponentialGivesEigensBits) {
  std::mt19937_64 rng(13);
  std::normal_distribution<double> normal;
  std::uniform_int_distribution<int> small_int(-2, 2), pick(0, 5);
  std::uniform_real_distribution<double> interval_s(0.0, 2.0);
  int compared = 0, unequal = 0, zero_entries = 0, held = 0, eigen_path = 0, held_rows = 0, steps_held_rows = 0;
  int levels = 0;
  for (pade::Level level : pade::kLevels) levels += pade::Runs(level);
  const auto compare = [&](const StackMatrix& M, const char* kind) {
    const StackMatrix eigen = M.exp();
    const int r = RowsBeforeZeros(M);
    const bool has_held_rows = r > 0 && r < M.rows();
    held_rows += has_held_rows;
    for (pade::Level level : pade::kLevels) {
      if (!pade::Runs(level)) continue;
      StackMatrix mine;
      const PadePath path = PadeExponential(M, mine, level);
      held += path == PadePath::kHeld;
      if (M.rows() <= kMaxPadeDim) {
        eigen_path += path == PadePath::kEigen;
        steps_held_rows += has_held_rows;
      }
      ++compared;
      bool same = mine.rows() == eigen.rows() && mine.cols() == eigen.cols();
      for (Eigen::Index p = 0; same && p < eigen.size(); ++p) {
        const double a = mine.data()[p], b = eigen.data()[p];
        same = std::memcmp(&a, &b, sizeof a) == 0 || (r < M.rows() && a == 0.0 && b == 0.0) ||
               (std::isnan(a) && std::isnan(b));
      }
      if (!same && ++unequal <= 5)
        ADD_FAILURE() << pade::Name(level) << ", " << kind << ", " << M.rows() << " rows:\n"
                      << M << "\ngives\n"
                      << mine << "\nagainst\n"
                      << eigen;
    }
  };
  for (int dim = 1; dim <= kMaxStackExpDim; ++dim) {
    for (double scale : {1e-4, 1e-2, 0.1, 0.3, 1.0, 2.0, 5.0, 30.0, 1e3}) {
      for (int trial = 0; trial < 60; ++trial) {
        StackMatrix M(dim, dim);
        for (double& m : M.reshaped()) {
          switch (trial % 4 == 0 ? 0 : pick(rng)) {
            case 0: m = scale * normal(rng); break;
            case 1: m = 0.0, ++zero_entries; break;
            case 2: m = -0.0, ++zero_entries; break;
            case 3: m = scale * small_int(rng); break;
            default: m = scale * normal(rng);
          }
        }
        if (trial % 7 == 3) M.col(trial % dim).setZero();
        if (trial % 3 == 1 && dim > 1) M.bottomRows(1 + trial / 3 % (dim - 1)).setConstant(trial % 2 ? 0.0 : -0.0);
        compare(M, "random");
      }
    }
  }
  for (const auto& [n, m] : {std::pair<int, int>{1, 1}, {2, 1}, {2, 2}, {3, 1}, {4, 2}}) {
    for (int trial = 0; trial < 200; ++trial) {
      const int dim = n + m + 2;
      StackMatrix M = StackMatrix::Zero(dim, dim);
      for (int j = 0; j < n + m; ++j)
        for (int i = 0; i < n; ++i) M(i, j) = normal(rng);
      if (trial % 2) {
        M(0, n + m) = normal(rng);
        M(n + m, n + m + 1) = 2.0, M(n + m + 1, n + m) = -2.0;
      }
      const StackMatrix Mh = M * interval_s(rng);
      compare(Mh, "augmented");
    }
  }
  // not finite: the held rows' steps leave them to the dense steps
  for (int dim = 2; dim <= kMaxPadeDim; ++dim) {
    StackMatrix M = StackMatrix::Zero(dim, dim);
    M(0, 0) = 800.0, M(0, dim - 1) = 1.0;
    compare(M, "overflowing");
    M(0, 0) = std::numeric_limits<double>::quiet_NaN();
    compare(M, "NaN");
  }
  EXPECT_EQ(unequal, 0) << " of " << compared;
  EXPECT_GT(compared, 5000 * levels);
  EXPECT_GT(zero_entries, 1000);
  EXPECT_GT(held_rows, 1500);
  // where the steps run (not Eigen's exp()), the held rows' steps take all but the
  // matrices whose values overflow
  if (eigen_path == 0) {
    EXPECT_GT(held, steps_held_rows * 9 / 10);
  }
}

TEST(LinearPlant, KeptExponentialsGiveTheBitsOfFreshOnes) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal;
  std::uniform_int_distribution<Tick> random_ns(1, 2'000'000'000);
  const std::vector<Tick> fixed_ns = {100'000'000, 200'000'000, 300'000'000, 500'000'000, 800'000'000};
  for (const auto& [n, m] : {std::pair<int, int>{1, 1}, {2, 1}, {2, 2}, {3, 1}, {3, 2}, {4, 2}, {6, 3}}) {
    control::PlantModel model;
    model.A = Eigen::MatrixXd(n, n);
    model.B = Eigen::MatrixXd(n, m);
    for (double& a : model.A.reshaped()) a = 0.3 * normal(rng);
    model.A -= 1.5 * Eigen::MatrixXd::Identity(n, n);  // stable: the states stay of order 1
    for (double& b : model.B.reshaped()) b = normal(rng);
    Eigen::VectorXd x0(n);
    for (double& x : x0) x = normal(rng);
    LinearPlant plant(model, nullptr, x0, 1e300);
    // the augmented system of linear_plant.h without a disturbance: ω = 0, s = 0, c = 1
    const int dim = n + m + 2;
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(dim, dim);
    M.topLeftCorner(n, n) = model.A;
    M.block(0, n, n, m) = model.B;
    Eigen::VectorXd xi = Eigen::VectorXd::Zero(dim);
    xi.head(n) = x0;
    xi(n + m + 1) = 1.0;
    Tick t_ns = 0;
    int unequal = 0;
    for (int i = 0; i < 4000 && unequal == 0; ++i) {
      const Tick dt = i % 2 ? fixed_ns[static_cast<size_t>(i / 2) % fixed_ns.size()] : random_ns(rng);
      if (i % 3 == 0) {
        Eigen::VectorXd u(m);
        for (double& v : u) v = 0.1 * normal(rng);
        plant.SetInput(u);
        xi.segment(n, m) = u;
      }
      t_ns += dt;
      plant.AdvanceTo(t_ns);
      const Eigen::MatrixXd Mh = M * core::TicksToSeconds(dt);
      ExpTimes(Mh, xi);
      if (!SameBits(plant.State(), xi.head(n))) {
        ++unequal;
        ADD_FAILURE() << "n " << n << ", step " << i << ": " << plant.State().transpose() << " against "
                      << xi.head(n).transpose();
      }
    }
    EXPECT_EQ(plant.status(), RunStatus::kOk);
  }
}

}  // namespace
}  // namespace twin::engine
