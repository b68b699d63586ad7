// The steps of Eigen 3.4.0's matrix exponential (unsupported/Eigen/src/MatrixFunctions/
// MatrixExponential.h) for square matrices of 1 to kMaxPadeDim rows, each in the order and
// with the operations Eigen's evaluators take for dynamic-size double matrices on the
// x86-64 baseline (pade_exponential.h). Built once per x86-64 level (engine/plant/
// CMakeLists.txt), each in a namespace of its own and with -ffp-contract=off: no product
// is fused with a sum, as in Eigen's SSE2 code, and each operation is one IEEE-rounded
// operation on every level, so only the vectors' width differs. Eigen's own code is not
// seen here: the levels share no inline code, and the matrices come and go as arrays.
#include <immintrin.h>
#include <algorithm>
#include <cmath>
#include <utility>

#include "engine/plant/pade_levels.h"

namespace twin::engine::pade::TWIN_PADE_LEVEL {
namespace {

// a column-major N × N matrix
template <int N>
struct Square {
  double a[N * N];
  double& operator()(int i, int j) { return a[i + N * j]; }
  double operator()(int i, int j) const { return a[i + N * j]; }
};

inline double Id(int i, int j) { return i == j ? 1.0 : 0.0; }

// C = A B as Eigen's lazy (coefficient-based) product for small dynamic sizes assigns it
// (GeneralProduct.h, ProductEvaluators.h, AssignEvaluator.h's slice-vectorized loop): in
// each column, the rows from the column's first 16-byte-aligned one are taken two at a
// time as a packet that starts at +0 and adds a_ik b_kj for k = 0, 1, …; the others are
// the scalar sum a_i0 b_0j + a_i1 b_1j + …. The aligned start moves by N mod 2 per column.
template <int N>
double ScalarEntry(const Square<N>& A, const Square<N>& B, int i, int j) {
  double s = A(i, 0) * B(0, j);
#pragma GCC unroll 8
  for (int k = 1; k < N; ++k) s = s + A(i, k) * B(k, j);
  return s;
}

template <int N>
Square<N> Product(const Square<N>& A, const Square<N>& B) {
  Square<N> C;
#pragma GCC unroll 8
  for (int j = 0; j < N; ++j) {
    const int aligned_start = N % 2 ? std::min(j & 1, N) : 0;
    const int aligned_end = aligned_start + ((N - aligned_start) & ~1);
    for (int i = 0; i < aligned_start; ++i) C(i, j) = ScalarEntry(A, B, i, j);
    int i = aligned_start;
#ifdef __AVX__
    // two packets side by side: each lane takes the same operations in the same order
#pragma GCC unroll 2
    for (; i + 4 <= aligned_end; i += 4) {
      __m256d s = _mm256_setzero_pd();
#pragma GCC unroll 8
      for (int k = 0; k < N; ++k)
        s = _mm256_add_pd(_mm256_mul_pd(_mm256_loadu_pd(A.a + i + N * k), _mm256_set1_pd(B(k, j))), s);
      _mm256_storeu_pd(&C(i, j), s);
    }
#endif
#pragma GCC unroll 4
    for (; i < aligned_end; i += 2) {
      __m128d s = _mm_setzero_pd();
#pragma GCC unroll 8
      for (int k = 0; k < N; ++k) s = _mm_add_pd(_mm_mul_pd(_mm_loadu_pd(A.a + i + N * k), _mm_set1_pd(B(k, j))), s);
      _mm_storeu_pd(&C(i, j), s);
    }
    for (int i = aligned_end; i < N; ++i) C(i, j) = ScalarEntry(A, B, i, j);
  }
  return C;
}

// Σ_i |m_ij| of column j as Redux.h's linear vectorized sum adds it: lanes of two from
// row 0, two such pairs of lanes side by side, then the lanes' sum and the rows left over
template <int N>
double ColumnAbsSum(const double* c) {
  constexpr int kAligned = N / 2 * 2, kAligned2 = N / 4 * 4;
  if constexpr (kAligned == 0) {
    return std::fabs(c[0]);
  } else {
    double l0 = std::fabs(c[0]), l1 = std::fabs(c[1]);
    if constexpr (kAligned > 2) {
      double m0 = std::fabs(c[2]), m1 = std::fabs(c[3]);
      for (int i = 4; i < kAligned2; i += 4) {
        l0 = l0 + std::fabs(c[i]), l1 = l1 + std::fabs(c[i + 1]);
        m0 = m0 + std::fabs(c[i + 2]), m1 = m1 + std::fabs(c[i + 3]);
      }
      l0 = l0 + m0, l1 = l1 + m1;
      if constexpr (kAligned > kAligned2) l0 = l0 + std::fabs(c[kAligned2]), l1 = l1 + std::fabs(c[kAligned2 + 1]);
    }
    double sum = l0 + l1;
    for (int i = kAligned; i < N; ++i) sum = sum + std::fabs(c[i]);
    return sum;
  }
}

// The Padé approximants of MatrixExponential.h: U and V with exp(A) ≈ (V − U)⁻¹ (V + U),
// each sum of terms in Eigen's order. Its coefficients are long double literals rounded
// to double, as Eigen's RealScalar b[] holds them.
template <int N>
void Pade3(const Square<N>& A, Square<N>& U, Square<N>& V) {
  constexpr double b[] = {120.L, 60.L, 12.L, 1.L};
  const Square<N> A2 = Product(A, A);
  Square<N> tmp;
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < N; ++i) {
      tmp(i, j) = b[3] * A2(i, j) + b[1] * Id(i, j);
      V(i, j) = b[2] * A2(i, j) + b[0] * Id(i, j);
    }
  U = Product(A, tmp);
}

template <int N>
void Pade5(const Square<N>& A, Square<N>& U, Square<N>& V) {
  constexpr double b[] = {30240.L, 15120.L, 3360.L, 420.L, 30.L, 1.L};
  const Square<N> A2 = Product(A, A);
  const Square<N> A4 = Product(A2, A2);
  Square<N> tmp;
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < N; ++i) {
      tmp(i, j) = b[5] * A4(i, j) + b[3] * A2(i, j) + b[1] * Id(i, j);
      V(i, j) = b[4] * A4(i, j) + b[2] * A2(i, j) + b[0] * Id(i, j);
    }
  U = Product(A, tmp);
}

template <int N>
void Pade7(const Square<N>& A, Square<N>& U, Square<N>& V) {
  constexpr double b[] = {17297280.L, 8648640.L, 1995840.L, 277200.L, 25200.L, 1512.L, 56.L, 1.L};
  const Square<N> A2 = Product(A, A);
  const Square<N> A4 = Product(A2, A2);
  const Square<N> A6 = Product(A4, A2);
  Square<N> tmp;
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < N; ++i) {
      tmp(i, j) = b[7] * A6(i, j) + b[5] * A4(i, j) + b[3] * A2(i, j) + b[1] * Id(i, j);
      V(i, j) = b[6] * A6(i, j) + b[4] * A4(i, j) + b[2] * A2(i, j) + b[0] * Id(i, j);
    }
  U = Product(A, tmp);
}

template <int N>
void Pade9(const Square<N>& A, Square<N>& U, Square<N>& V) {
  constexpr double b[] = {17643225600.L, 8821612800.L, 2075673600.L, 302702400.L, 30270240.L,
                          2162160.L,     110880.L,     3960.L,       90.L,        1.L};
  const Square<N> A2 = Product(A, A);
  const Square<N> A4 = Product(A2, A2);
  const Square<N> A6 = Product(A4, A2);
  const Square<N> A8 = Product(A6, A2);
  Square<N> tmp;
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < N; ++i) {
      tmp(i, j) = b[9] * A8(i, j) + b[7] * A6(i, j) + b[5] * A4(i, j) + b[3] * A2(i, j) + b[1] * Id(i, j);
      V(i, j) = b[8] * A8(i, j) + b[6] * A6(i, j) + b[4] * A4(i, j) + b[2] * A2(i, j) + b[0] * Id(i, j);
    }
  U = Product(A, tmp);
}

template <int N>
void Pade13(const Square<N>& A, Square<N>& U, Square<N>& V) {
  constexpr double b[] = {64764752532480000.L,
                          32382376266240000.L,
                          7771770303897600.L,
                          1187353796428800.L,
                          129060195264000.L,
                          10559470521600.L,
                          670442572800.L,
                          33522128640.L,
                          1323241920.L,
                          40840800.L,
                          960960.L,
                          16380.L,
                          182.L,
                          1.L};
  const Square<N> A2 = Product(A, A);
  const Square<N> A4 = Product(A2, A2);
  const Square<N> A6 = Product(A4, A2);
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < N; ++i) V(i, j) = b[13] * A6(i, j) + b[11] * A4(i, j) + b[9] * A2(i, j);
  Square<N> tmp = Product(A6, V);
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < N; ++i) tmp(i, j) += b[7] * A6(i, j) + b[5] * A4(i, j) + b[3] * A2(i, j) + b[1] * Id(i, j);
  U = Product(A, tmp);
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < N; ++i) tmp(i, j) = b[12] * A6(i, j) + b[10] * A4(i, j) + b[8] * A2(i, j);
  V = Product(A6, tmp);
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < N; ++i) V(i, j) += b[6] * A6(i, j) + b[4] * A4(i, j) + b[2] * A2(i, j) + b[0] * Id(i, j);
}

// X = D⁻¹ X by PartialPivLU (LU.h's unblocked factorization for up to 16 rows, then
// TriangularSolverMatrix.h's solves with L and U in panels of four rows, the rows below
// or above a panel updated as its block product sums them, from +0). Both matrices are
// held by rows: each step acts on each entry of a row alone, so a row's entries are
// taken side by side, in vectors as wide as the level's
template <int N>
struct Rows {
  double r[N][N];
};

template <int N>
void Solve(Rows<N>& lu, Rows<N>& x) {
  int transposition[N];
#pragma GCC unroll 8
  for (int k = 0; k < N; ++k) {
    // the first row of the largest |entry| in column k from the diagonal down
    int p = k;
    double biggest = std::fabs(lu.r[k][k]);
    for (int i = k + 1; i < N; ++i) {
      const double score = std::fabs(lu.r[i][k]);
      if (score > biggest) biggest = score, p = i;
    }
    transposition[k] = p;
    if (biggest != 0.0) {
      if (p != k)
        for (int j = 0; j < N; ++j) std::swap(lu.r[k][j], lu.r[p][j]);
      const double pivot = lu.r[k][k];
      for (int i = k + 1; i < N; ++i) lu.r[i][k] = lu.r[i][k] / pivot;
    }
    for (int i = k + 1; i < N; ++i) {
      const double l = lu.r[i][k];
      for (int j = k + 1; j < N; ++j) lu.r[i][j] = lu.r[i][j] - lu.r[k][j] * l;
    }
  }
#pragma GCC unroll 8
  for (int k = 0; k < N; ++k)
    if (transposition[k] != k)
      for (int j = 0; j < N; ++j) std::swap(x.r[k][j], x.r[transposition[k]][j]);
  constexpr int kPanel = 4;  // Eigen's gebp_traits<double, double>: mr = nr = 4 without FMA
  // L, unit lower, panels from the top
#pragma GCC unroll 2
  for (int k1 = 0; k1 < N; k1 += kPanel) {
    const int w = std::min(N - k1, kPanel);
#pragma GCC unroll 4
    for (int i = k1; i < k1 + w; ++i)
#pragma GCC unroll 4
      for (int r = i + 1; r < k1 + w; ++r) {
        const double l = lu.r[r][i];
        for (int j = 0; j < N; ++j) x.r[r][j] = x.r[r][j] - x.r[i][j] * l;
      }
#pragma GCC unroll 4
    for (int r = k1 + w; r < N; ++r) {
      double c[N] = {};
#pragma GCC unroll 4
      for (int k = k1; k < k1 + w; ++k) {
        const double l = lu.r[r][k];
        for (int j = 0; j < N; ++j) c[j] = l * x.r[k][j] + c[j];
      }
      for (int j = 0; j < N; ++j) x.r[r][j] = x.r[r][j] + -1.0 * c[j];
    }
  }
  // U, panels from the bottom, each row scaled by its diagonal's reciprocal
#pragma GCC unroll 2
  for (int k1 = 0; k1 < N; k1 += kPanel) {
    const int w = std::min(N - k1, kPanel);
    const int top = N - k1 - w;  // the panel is rows top … N − k1 − 1
#pragma GCC unroll 4
    for (int i = N - k1 - 1; i >= top; --i) {
      const double a = 1.0 / lu.r[i][i];
      for (int j = 0; j < N; ++j) x.r[i][j] = x.r[i][j] * a;
#pragma GCC unroll 4
      for (int r = top; r < i; ++r) {
        const double u = lu.r[r][i];
        for (int j = 0; j < N; ++j) x.r[r][j] = x.r[r][j] - x.r[i][j] * u;
      }
    }
#pragma GCC unroll 4
    for (int r = 0; r < top; ++r) {
      double c[N] = {};
#pragma GCC unroll 4
      for (int k = top; k < top + w; ++k) {
        const double u = lu.r[r][k];
        for (int j = 0; j < N; ++j) c[j] = u * x.r[k][j] + c[j];
      }
      for (int j = 0; j < N; ++j) x.r[r][j] = x.r[r][j] + -1.0 * c[j];
    }
  }
}

template <int N>
void Exponential(const double* m, double* e) {
  Square<N> A;
  for (int p = 0; p < N * N; ++p) A.a[p] = m[p];
  double l1norm = ColumnAbsSum<N>(&A(0, 0));
  for (int j = 1; j < N; ++j) l1norm = std::max(l1norm, ColumnAbsSum<N>(&A(0, j)));
  Square<N> U, V;
  int squarings = 0;
  if (l1norm < 1.495585217958292e-002) {
    Pade3(A, U, V);
  } else if (l1norm < 2.539398330063230e-001) {
    Pade5(A, U, V);
  } else if (l1norm < 9.504178996162932e-001) {
    Pade7(A, U, V);
  } else if (l1norm < 2.097847961257068e+000) {
    Pade9(A, U, V);
  } else {
    const double maxnorm = 5.371920351148152;
    std::frexp(l1norm / maxnorm, &squarings);
    if (squarings < 0) squarings = 0;
    for (double& a : A.a) a = std::ldexp(a, -squarings);
    Pade13(A, U, V);
  }
  Rows<N> numer, denom;
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < N; ++i) {
      numer.r[i][j] = U(i, j) + V(i, j);
      denom.r[i][j] = -U(i, j) + V(i, j);
    }
  Solve(denom, numer);
  Square<N> X;
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < N; ++i) X(i, j) = numer.r[i][j];
  for (int i = 0; i < squarings; ++i) X = Product(X, X);
  for (int p = 0; p < N * N; ++p) e[p] = X.a[p];
}

}  // namespace

extern const Exponentials kExponentials;  // the dispatcher's (pade_exponential.cpp)
const Exponentials kExponentials = {&Exponential<1>, &Exponential<2>, &Exponential<3>,
                                    &Exponential<4>, &Exponential<5>, &Exponential<6>};

}  // namespace twin::engine::pade::TWIN_PADE_LEVEL
