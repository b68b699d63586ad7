// The builds of the matrix exponential's steps (pade_levels.cpp), one per x86-64 level:
// the baseline (SSE2) and x86-64-v3 (AVX2), which takes four rows of a product's column
// at once where the baseline takes two; the loops the compiler vectorizes, a row of the
// LU solve among them, take two entries at once at both (engine/plant/CMakeLists.txt).
// Every level gives the same bits. This header holds declarations only: the levels'
// objects must share no inline code.
#pragma once

namespace twin::engine::pade {

// the largest matrix the steps are built for; above it Eigen's products of small
// matrices take their blocked path (rows + columns + depth ≥ 20)
inline constexpr int kMaxDim = 6;

// e = exp(m) for column-major N × N arrays, N = 1 … kMaxDim at index N − 1
using Exponential = void (*)(const double* m, double* e);
using Exponentials = Exponential[kMaxDim];
// the same for m whose rows from r on are zero (0 < r < N), with the dense steps' values:
// only a zero's sign may differ. False, e untouched, where their bits need the dense steps
// (a value that is not finite, a zero pivot)
using HeldExponential = bool (*)(const double* m, double* e, int r);
using HeldExponentials = HeldExponential[kMaxDim];

enum class Level { kBaseline, kX86_64_V3 };
inline constexpr Level kLevels[] = {Level::kBaseline, Level::kX86_64_V3};

const char* Name(Level level);
bool Runs(Level level);  // whether this build has the level and this CPU runs it

}  // namespace twin::engine::pade
