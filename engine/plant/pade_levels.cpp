// The steps of Eigen 3.4.0's matrix exponential (unsupported/Eigen/src/MatrixFunctions/
// MatrixExponential.h) for square matrices of 1 to kMaxPadeDim rows, each in the order and
// with the operations Eigen's evaluators take for dynamic-size double matrices on the
// x86-64 baseline (pade_exponential.h). Built once per x86-64 level (engine/plant/
// CMakeLists.txt), each in a namespace of its own and with -ffp-contract=off: no product
// is fused with a sum, as in Eigen's SSE2 code, and each operation is one IEEE-rounded
// operation on every level, so only the vectors' width differs. Eigen's own code is not
// seen here: the levels share no inline code, and the matrices come and go as arrays.
// The held rows' steps (Held, HeldExponential) are the same steps for a generator whose
// last rows are zero, without the products with those zeros.
#include <immintrin.h>
#include <algorithm>
#include <cmath>
#include <utility>  // std::swap, std::integer_sequence

#include "engine/plant/pade_levels.h"

namespace twin::engine::pade::TWIN_PADE_LEVEL {
namespace {

// a column-major N × N matrix
template <int N>
struct Square {
  Square() {}  // the entries are set by whoever makes it
  double a[N * N];
  double& operator()(int i, int j) { return a[i + N * j]; }
  double operator()(int i, int j) const { return a[i + N * j]; }
};

inline double Id(int i, int j) { return i == j ? 1.0 : 0.0; }

// f(i, j, δ_ij) for every entry
template <int N, class F>
void Each(const Square<N>&, F f) {
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < N; ++i) f(i, j, Id(i, j));
}

template <int N>
Square<N> Blank(const Square<N>&) {
  return Square<N>();
}

// An N × N matrix whose rows from r on are zero but for their diagonal, by rows: the
// powers and Padé terms of a generator whose rows from r on are zero (the states that
// stay constant: held inputs, an oscillator at rest; exp = [[E11, E12], [0, I]]). Each
// of the dense steps' sums over such a matrix adds exact zeros (a product with an entry
// off the held rows' diagonal) to the sums these steps form in the same order, which
// leaves every value as it is: what they skip can change the sign of a zero only.
template <int N, int R>
struct Held {
  static_assert(0 < R && R < N);
  Held() {}                    // the entries are set by whoever makes it
  static constexpr int r = R;  // the rows before the held ones
  // entry (i, j) of a row before the held ones, or (k, k) of a held row
  double& operator()(int i, int j) { return i < R ? top[i][j] : diagonal[i - R]; }
  double operator()(int i, int j) const { return i < R ? top[i][j] : diagonal[i - R]; }

 private:
  double top[R][N];
  double diagonal[N - R];
};

// f(i, j, δ_ij) for the rows before the held ones, f(k, k, 1) for the held diagonal
template <int N, int R, class F>
void Each(const Held<N, R>& m, F f) {
  for (int i = 0; i < m.r; ++i)
    for (int j = 0; j < N; ++j) f(i, j, Id(i, j));
  for (int k = m.r; k < N; ++k) f(k, k, 1.0);
}

template <int N, int R>
Held<N, R> Blank(const Held<N, R>&) {
  return Held<N, R>();
}

template <int N, int R>
bool AllFinite(const Held<N, R>& m) {
  bool finite = true;
  Each(m, [&](int i, int j, double) { finite &= std::isfinite(m(i, j)); });
  return finite;
}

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

// C = A B with the dense product's sums: a_ik b_kj for k < r, then, in the held
// columns j ≥ r, the one term of the held rows, a_ij b_jj, where b_jj is not zero; the
// other terms are zero
template <int N, int R>
Held<N, R> Product(const Held<N, R>& A, const Held<N, R>& B) {
  constexpr int r = R;
  Held<N, R> C;
  for (int i = 0; i < r; ++i) {
    double c[N];
    for (int j = 0; j < N; ++j) c[j] = A(i, 0) * B(0, j);
    for (int k = 1; k < r; ++k) {
      const double a = A(i, k);
      for (int j = 0; j < N; ++j) c[j] = a * B(k, j) + c[j];
    }
    for (int j = r; j < N; ++j)
      if (B(j, j) != 0.0) c[j] = A(i, j) * B(j, j) + c[j];
    for (int j = 0; j < N; ++j) C(i, j) = c[j];
  }
  for (int k = r; k < N; ++k) C(k, k) = A(k, k) * B(k, k);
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
template <class Mat>
void Pade3(const Mat& A, Mat& U, Mat& V) {
  constexpr double b[] = {120.L, 60.L, 12.L, 1.L};
  const Mat A2 = Product(A, A);
  Mat tmp = Blank(A);
  Each(A, [&](int i, int j, double id) {
    tmp(i, j) = b[3] * A2(i, j) + b[1] * id;
    V(i, j) = b[2] * A2(i, j) + b[0] * id;
  });
  U = Product(A, tmp);
}

template <class Mat>
void Pade5(const Mat& A, Mat& U, Mat& V) {
  constexpr double b[] = {30240.L, 15120.L, 3360.L, 420.L, 30.L, 1.L};
  const Mat A2 = Product(A, A);
  const Mat A4 = Product(A2, A2);
  Mat tmp = Blank(A);
  Each(A, [&](int i, int j, double id) {
    tmp(i, j) = b[5] * A4(i, j) + b[3] * A2(i, j) + b[1] * id;
    V(i, j) = b[4] * A4(i, j) + b[2] * A2(i, j) + b[0] * id;
  });
  U = Product(A, tmp);
}

template <class Mat>
void Pade7(const Mat& A, Mat& U, Mat& V) {
  constexpr double b[] = {17297280.L, 8648640.L, 1995840.L, 277200.L, 25200.L, 1512.L, 56.L, 1.L};
  const Mat A2 = Product(A, A);
  const Mat A4 = Product(A2, A2);
  const Mat A6 = Product(A4, A2);
  Mat tmp = Blank(A);
  Each(A, [&](int i, int j, double id) {
    tmp(i, j) = b[7] * A6(i, j) + b[5] * A4(i, j) + b[3] * A2(i, j) + b[1] * id;
    V(i, j) = b[6] * A6(i, j) + b[4] * A4(i, j) + b[2] * A2(i, j) + b[0] * id;
  });
  U = Product(A, tmp);
}

template <class Mat>
void Pade9(const Mat& A, Mat& U, Mat& V) {
  constexpr double b[] = {17643225600.L, 8821612800.L, 2075673600.L, 302702400.L, 30270240.L,
                          2162160.L,     110880.L,     3960.L,       90.L,        1.L};
  const Mat A2 = Product(A, A);
  const Mat A4 = Product(A2, A2);
  const Mat A6 = Product(A4, A2);
  const Mat A8 = Product(A6, A2);
  Mat tmp = Blank(A);
  Each(A, [&](int i, int j, double id) {
    tmp(i, j) = b[9] * A8(i, j) + b[7] * A6(i, j) + b[5] * A4(i, j) + b[3] * A2(i, j) + b[1] * id;
    V(i, j) = b[8] * A8(i, j) + b[6] * A6(i, j) + b[4] * A4(i, j) + b[2] * A2(i, j) + b[0] * id;
  });
  U = Product(A, tmp);
}

template <class Mat>
void Pade13(const Mat& A, Mat& U, Mat& V) {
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
  const Mat A2 = Product(A, A);
  const Mat A4 = Product(A2, A2);
  const Mat A6 = Product(A4, A2);
  Each(A, [&](int i, int j, double) { V(i, j) = b[13] * A6(i, j) + b[11] * A4(i, j) + b[9] * A2(i, j); });
  Mat tmp = Product(A6, V);
  Each(A,
       [&](int i, int j, double id) { tmp(i, j) += b[7] * A6(i, j) + b[5] * A4(i, j) + b[3] * A2(i, j) + b[1] * id; });
  U = Product(A, tmp);
  Each(A, [&](int i, int j, double) { tmp(i, j) = b[12] * A6(i, j) + b[10] * A4(i, j) + b[8] * A2(i, j); });
  V = Product(A6, tmp);
  Each(A, [&](int i, int j, double id) { V(i, j) += b[6] * A6(i, j) + b[4] * A4(i, j) + b[2] * A2(i, j) + b[0] * id; });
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

// Solve's steps for D and X of the same held rows (Held): the factorization pivots in the
// rows before them, and the held rows' diagonal takes part where the dense steps'
// products meet it. Returns false where a pivot is zero or the factors are not finite
template <int N, int R>
bool SolveHeld(Held<N, R>& lu, Held<N, R>& x) {
  constexpr int r = R;
  int transposition[N];
  for (int k = 0; k < r; ++k) {
    int p = k;
    double biggest = std::fabs(lu(k, k));
    for (int i = k + 1; i < r; ++i) {
      const double score = std::fabs(lu(i, k));
      if (score > biggest) biggest = score, p = i;
    }
    if (biggest == 0.0) return false;
    transposition[k] = p;
    if (p != k)
      for (int j = 0; j < N; ++j) std::swap(lu(k, j), lu(p, j));
    const double pivot = lu(k, k);
    for (int i = k + 1; i < r; ++i) lu(i, k) = lu(i, k) / pivot;
    for (int i = k + 1; i < r; ++i) {
      const double l = lu(i, k);
      for (int j = k + 1; j < N; ++j) lu(i, j) = lu(i, j) - lu(k, j) * l;
    }
  }
  for (int k = r; k < N; ++k)
    if (lu(k, k) == 0.0) return false;
  if (!AllFinite(lu)) return false;
  for (int k = 0; k < r; ++k)
    if (transposition[k] != k)
      for (int j = 0; j < N; ++j) std::swap(x(k, j), x(transposition[k], j));
  constexpr int kPanel = 4;
  // L, unit lower, panels from the top: the held rows' multipliers are zero
  for (int k1 = 0; k1 < N; k1 += kPanel) {
    const int w = std::min(N - k1, kPanel);
    const int end = std::min(k1 + w, r);
    for (int i = k1; i < end; ++i)
      for (int row = i + 1; row < end; ++row) {
        const double l = lu(row, i);
        for (int j = 0; j < N; ++j) x(row, j) = x(row, j) - x(i, j) * l;
      }
    for (int row = k1 + w; row < r; ++row) {
      double c[N] = {};
      for (int k = k1; k < k1 + w; ++k) {
        const double l = lu(row, k);
        for (int j = 0; j < N; ++j) c[j] = l * x(k, j) + c[j];
      }
      for (int j = 0; j < N; ++j) x(row, j) = x(row, j) + -1.0 * c[j];
    }
  }
  // U, panels from the bottom: a held row k has its diagonal only, so it reaches the
  // rows above it in column k only
  for (int k1 = 0; k1 < N; k1 += kPanel) {
    const int w = std::min(N - k1, kPanel);
    const int top = N - k1 - w;
    for (int i = N - k1 - 1; i >= top; --i) {
      const double a = 1.0 / lu(i, i);
      if (i >= r) {
        x(i, i) = x(i, i) * a;
        for (int row = top; row < std::min(i, r); ++row) x(row, i) = x(row, i) - x(i, i) * lu(row, i);
      } else {
        for (int j = 0; j < N; ++j) x(i, j) = x(i, j) * a;
        for (int row = top; row < i; ++row) {
          const double u = lu(row, i);
          for (int j = 0; j < N; ++j) x(row, j) = x(row, j) - x(i, j) * u;
        }
      }
    }
    for (int row = 0; row < std::min(top, r); ++row) {
      double c[N] = {};
      for (int k = top; k < top + w; ++k) {
        const double u = lu(row, k);
        if (k < r) {
          for (int j = 0; j < N; ++j) c[j] = u * x(k, j) + c[j];
        } else {
          c[k] = u * x(k, k) + c[k];
        }
      }
      for (int j = 0; j < N; ++j) x(row, j) = x(row, j) + -1.0 * c[j];
    }
  }
  return true;
}

// ‖m‖₁ of a column-major N × N array, as Eigen's cwiseAbs().colwise().sum().maxCoeff()
template <int N>
double L1Norm(const double* m) {
  double l1norm = ColumnAbsSum<N>(m);
  for (int j = 1; j < N; ++j) l1norm = std::max(l1norm, ColumnAbsSum<N>(m + N * j));
  return l1norm;
}

// U and V of MatrixExponential.h's choice for ‖A‖₁ = l1norm, A scaled by 2^-s where the
// degree 13 needs it; returns s, the squarings
template <class Mat>
int Approximant(double l1norm, Mat& A, Mat& U, Mat& V) {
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
    Each(A, [&](int i, int j, double) { A(i, j) = std::ldexp(A(i, j), -squarings); });
    Pade13(A, U, V);
  }
  return squarings;
}

template <int N>
void Exponential(const double* m, double* e) {
  Square<N> A;
  for (int p = 0; p < N * N; ++p) A.a[p] = m[p];
  Square<N> U, V;
  const int squarings = Approximant(L1Norm<N>(m), A, U, V);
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

// The same for m whose rows from r on are zero (Held). Returns false, e untouched,
// where a value is not finite or a pivot is zero: the dense steps' infinities and NaNs
// reach the entries these steps take as zero, and only the dense steps give their bits
template <int N, int R>
bool HeldExponential(const double* m, double* e) {
  constexpr int r = R;
  Held<N, R> A;
  for (int j = 0; j < N; ++j) {
    for (int i = 0; i < r; ++i) A(i, j) = m[i + N * j];
    if (j >= r) A(j, j) = m[j + N * j];
  }
  if (!AllFinite(A)) return false;
  Held<N, R> U, V;
  const int squarings = Approximant(L1Norm<N>(m), A, U, V);
  Held<N, R> numer, denom;
  Each(A, [&](int i, int j, double) {
    numer(i, j) = U(i, j) + V(i, j);
    denom(i, j) = -U(i, j) + V(i, j);
  });
  if (!AllFinite(denom) || !SolveHeld(denom, numer)) return false;
  Held<N, R> X = numer;
  for (int i = 0; i < squarings; ++i) X = Product(X, X);
  if (!AllFinite(X)) return false;
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < N; ++i) e[i + N * j] = i < r ? X(i, j) : i == j ? X(i, i) : 0.0;
  return true;
}

// HeldExponential<N, r> for the r of the call, 0 < r < N; false for any other r
template <int N, int... R>
bool HeldExponentialOf(const double* m, double* e, int r, std::integer_sequence<int, R...>) {
  bool done = false;
  ((r == R + 1 ? (done = HeldExponential<N, R + 1>(m, e), true) : false) || ...);
  return done;
}

template <int N>
bool HeldExponential(const double* m, double* e, int r) {
  if constexpr (N == 1) {
    return false;
  } else {
    return HeldExponentialOf<N>(m, e, r, std::make_integer_sequence<int, N - 1>());
  }
}

}  // namespace

extern const Exponentials kExponentials;  // the dispatcher's (pade_exponential.cpp)
const Exponentials kExponentials = {&Exponential<1>, &Exponential<2>, &Exponential<3>,
                                    &Exponential<4>, &Exponential<5>, &Exponential<6>};
extern const HeldExponentials kHeldExponentials;
const HeldExponentials kHeldExponentials = {&HeldExponential<1>, &HeldExponential<2>, &HeldExponential<3>,
                                            &HeldExponential<4>, &HeldExponential<5>, &HeldExponential<6>};

}  // namespace twin::engine::pade::TWIN_PADE_LEVEL
