// Which level of the exponential's steps runs (pade_levels.h), and Eigen's exp() where
// the steps do not give its bits. Built with -ffp-contract=off, as the levels are.
#include "engine/plant/pade_exponential.h"

#include <stdexcept>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

// the configuration whose bits the levels' steps reproduce
#if EIGEN_VERSION_AT_LEAST(3, 4, 0) && !EIGEN_VERSION_AT_LEAST(3, 4, 1) && defined(EIGEN_VECTORIZE_SSE2) && \
    !defined(EIGEN_VECTORIZE_AVX) && !defined(EIGEN_VECTORIZE_FMA) && !defined(__FMA__) &&                  \
    EIGEN_MAX_STATIC_ALIGN_BYTES == 16 && EIGEN_UNALIGNED_VECTORIZE
#define TWIN_PADE_AS_EIGEN_SSE2 1
#endif

namespace twin::engine {
namespace pade {

namespace baseline {
extern const Exponentials kExponentials;
extern const HeldExponentials kHeldExponentials;
}  // namespace baseline
#ifdef TWIN_PADE_WIDE_LEVELS
namespace x86_64_v3 {
extern const Exponentials kExponentials;
extern const HeldExponentials kHeldExponentials;
}  // namespace x86_64_v3
#endif

const char* Name(Level level) { return level == Level::kX86_64_V3 ? "x86-64-v3" : "baseline"; }

bool Runs(Level level) {
  if (level == Level::kBaseline) return true;
#ifdef TWIN_PADE_WIDE_LEVELS
  // libgcc's check covers the instructions and the operating system's saving of the
  // wider registers
  __builtin_cpu_init();
  if (level == Level::kX86_64_V3) return __builtin_cpu_supports("x86-64-v3");
#endif
  return false;
}

namespace {

struct Steps {
  const Exponentials& dense;
  const HeldExponentials& held;
};

Steps StepsOf(Level level) {
  if (!Runs(level)) throw std::invalid_argument(std::string("this CPU does not run the exponential of ") + Name(level));
#ifdef TWIN_PADE_WIDE_LEVELS
  if (level == Level::kX86_64_V3) return {x86_64_v3::kExponentials, x86_64_v3::kHeldExponentials};
#endif
  return {baseline::kExponentials, baseline::kHeldExponentials};
}

const Steps& Widest() {
  static const Steps widest = StepsOf(Runs(Level::kX86_64_V3) ? Level::kX86_64_V3 : Level::kBaseline);
  return widest;
}

// the rows before m's last rows of zeros (n × n, column-major)
int RowsBeforeZeros(int n, const double* m) {
  int r = n;
  for (; r > 0; --r)
    for (int j = 0; j < n; ++j)
      if (m[r - 1 + n * j] != 0.0) return r;
  return r;
}

// e = exp(m) by the level's steps, 1 ≤ n ≤ kMaxPadeDim
PadePath ExponentialOf(const Steps& steps, int n, const double* m, double* e) {
  const int r = RowsBeforeZeros(n, m);
  if (r > 0 && r < n && steps.held[n - 1](m, e, r)) return PadePath::kHeld;
  steps.dense[n - 1](m, e);
  return PadePath::kDense;
}

}  // namespace
}  // namespace pade

namespace {

PadePath ExponentialBy(const pade::Steps& steps, const StackMatrix& M, StackMatrix& E) {
#ifdef TWIN_PADE_AS_EIGEN_SSE2
  const int n = static_cast<int>(M.rows());
  if (n >= 1 && n <= kMaxPadeDim && M.cols() == n) {
    double m[kMaxPadeDim * kMaxPadeDim] = {}, e[kMaxPadeDim * kMaxPadeDim];
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) m[i + n * j] = M(i, j);
    const PadePath path = pade::ExponentialOf(steps, n, m, e);
    E.resize(n, n);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) E(i, j) = e[i + n * j];
    return path;
  }
#else
  (void)steps;
#endif
  E = M.exp();
  return PadePath::kEigen;
}

}  // namespace

void PadeExponential(const StackMatrix& M, StackMatrix& E) { ExponentialBy(pade::Widest(), M, E); }

void PadeExponential(int n, const double* m, double* e) {
#ifdef TWIN_PADE_AS_EIGEN_SSE2
  if (n <= kMaxPadeDim) {
    pade::ExponentialOf(pade::Widest(), n, m, e);
    return;
  }
#endif
  // Eigen's exp() into a matrix of the stack's type, as PadeExponential(M, E) forms it:
  // its squarings' products take the path of that type
  const StackMatrix M = Eigen::Map<const Eigen::MatrixXd>(m, n, n);
  const StackMatrix E = M.exp();
  Eigen::Map<Eigen::MatrixXd>(e, n, n) = E;
}

PadePath PadeExponential(const StackMatrix& M, StackMatrix& E, pade::Level level) {
  return ExponentialBy(pade::StepsOf(level), M, E);
}

}  // namespace twin::engine
