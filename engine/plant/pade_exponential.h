// The matrix exponential exp(M) of the exact LTI plant (linear_plant.h) for the small
// augmented systems of Section VI, computed as Eigen 3.4.0's MatrixExponential does it
// for dynamic-size double matrices, in its bits, without its generic evaluators:
// Higham's scaling and squaring with a Padé approximant (N. J. Higham, "The scaling
// and squaring method for the matrix exponential revisited", SIAM J. Matrix Anal.
// Appl. 26(4), 2005): the degree 3, 5, 7, 9 or 13 chosen by ‖M‖₁, exp(M) ≈ (V − U)⁻¹
// (V + U) solved by LU with partial pivoting, then squared s times.
//
// The bits are those of Eigen's own code built for the x86-64 baseline (SSE2, packets of
// two doubles, no fused multiply-add): its products of small dynamic matrices sum each
// entry in order, from +0 in the rows it takes two at a time and from the first product
// in the others; its column sums of |M| add lanes pairwise; its triangular solves work in
// panels of four rows. Where the build differs (other vector widths, fused products,
// another Eigen), PadeExponential is Eigen's own exp(). The steps are built per x86-64
// level (pade_levels.h) and the widest this CPU runs is taken. The test compares each
// level with Eigen bit for bit, but for the zeros' signs below
// (tests/engine/linear_plant_test.cpp).
//
// Where the generator's last rows are zero (the held inputs of the zero-order hold, and
// the disturbance's oscillator where it does not turn), the steps skip the products with
// those rows' zeros (pade_levels.h's HeldExponential): the same values, in the same
// order, but for the sign a zero may take.
//
// Timing (BM_PlantExponential in tests/benchmarks/loop_benchmark.cpp, medians, pinned):
// Section VI's augmented 5 × 5 system over its sampling period, without the disturbance
// as the scene is shipped (the held rows' steps), 136 ns at the baseline and 132 ns at
// x86-64-v3; with it (the dense steps) 231 and 216 ns; Eigen's exp() 484 ns without it
// and 500 ns with it.
#pragma once

#include <Eigen/Core>

#include "engine/plant/pade_levels.h"

namespace twin::engine {

// up to this size the exponential's matrices live on the stack (Eigen's dynamic sizes
// with a fixed capacity): no heap, and the heap path's bits
inline constexpr int kMaxStackExpDim = 8;
using StackMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxStackExpDim, kMaxStackExpDim>;
using StackVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxStackExpDim, 1>;

// up to this size the exponential is the steps of pade_levels.cpp; above it Eigen's
// products of small matrices take its blocked path, and PadeExponential is Eigen's exp()
inline constexpr int kMaxPadeDim = pade::kMaxDim;

// which steps gave an exponential: the dense ones, those of a generator whose last rows
// are zero (pade_levels.h's HeldExponential), or Eigen's exp()
enum class PadePath { kDense, kHeld, kEigen };

// E = exp(M) for M square; E's bits are Eigen's M.exp()'s, but that where M's last rows
// are zero (the held inputs of linear_plant.h, an oscillator at rest) a zero entry may
// have the other sign. The first form takes the widest level this CPU runs; the second
// the one named, and throws std::invalid_argument where this CPU does not run it
void PadeExponential(const StackMatrix& M, StackMatrix& E);
PadePath PadeExponential(const StackMatrix& M, StackMatrix& E, pade::Level level);
// the same for column-major n × n arrays, 1 ≤ n ≤ kMaxStackExpDim, at the widest level
void PadeExponential(int n, const double* m, double* e);

}  // namespace twin::engine
