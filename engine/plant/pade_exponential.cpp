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
}
#ifdef TWIN_PADE_WIDE_LEVELS
namespace x86_64_v3 {
extern const Exponentials kExponentials;
}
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

const Exponentials& StepsOf(Level level) {
  if (!Runs(level)) throw std::invalid_argument(std::string("this CPU does not run the exponential of ") + Name(level));
#ifdef TWIN_PADE_WIDE_LEVELS
  if (level == Level::kX86_64_V3) return x86_64_v3::kExponentials;
#endif
  return baseline::kExponentials;
}

const Exponentials& Widest() {
  static const Exponentials& widest = StepsOf(Runs(Level::kX86_64_V3) ? Level::kX86_64_V3 : Level::kBaseline);
  return widest;
}

}  // namespace
}  // namespace pade

namespace {

void Steps(const pade::Exponentials& steps, const StackMatrix& M, StackMatrix& E) {
#ifdef TWIN_PADE_AS_EIGEN_SSE2
  const Eigen::Index n = M.rows();
  if (n >= 1 && n <= kMaxPadeDim && M.cols() == n) {
    double m[kMaxPadeDim * kMaxPadeDim], e[kMaxPadeDim * kMaxPadeDim];
    for (Eigen::Index j = 0; j < n; ++j)
      for (Eigen::Index i = 0; i < n; ++i) m[i + n * j] = M(i, j);
    steps[n - 1](m, e);
    E.resize(n, n);
    for (Eigen::Index j = 0; j < n; ++j)
      for (Eigen::Index i = 0; i < n; ++i) E(i, j) = e[i + n * j];
    return;
  }
#else
  (void)steps;
#endif
  E = M.exp();
}

}  // namespace

void PadeExponential(const StackMatrix& M, StackMatrix& E) { Steps(pade::Widest(), M, E); }

void PadeExponential(int n, const double* m, double* e) {
#ifdef TWIN_PADE_AS_EIGEN_SSE2
  if (n <= kMaxPadeDim) return pade::Widest()[n - 1](m, e);
#endif
  // Eigen's exp() into a matrix of the stack's type, as PadeExponential(M, E) forms it:
  // its squarings' products take the path of that type
  const StackMatrix M = Eigen::Map<const Eigen::MatrixXd>(m, n, n);
  const StackMatrix E = M.exp();
  Eigen::Map<Eigen::MatrixXd>(e, n, n) = E;
}

void PadeExponential(const StackMatrix& M, StackMatrix& E, pade::Level level) { Steps(pade::StepsOf(level), M, E); }

}  // namespace twin::engine
