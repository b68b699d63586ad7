// The per-pixel loops of pixel_loops.h, built once per x86-64 level: TWIN_PIXEL_LEVEL
// names the level's namespace and the build gives its -march (vision/CMakeLists.txt).
// Everything here but the level's table has internal linkage, and no header with inline
// code is included, so that no function built for a wider level can stand in for the
// baseline's elsewhere. restrict: an output could otherwise alias an input, which keeps
// the compiler from vectorizing.
#include "vision/pixels/pixel_loops.h"

#include <immintrin.h>

#ifndef TWIN_PIXEL_LEVEL
#error "TWIN_PIXEL_LEVEL names the level this file is built for"
#endif

namespace twin::vision::pixels::TWIN_PIXEL_LEVEL {
namespace {

// std::min and std::max's operations, in their operands' order
inline float Min(float a, float b) { return b < a ? b : a; }
inline float Max(float a, float b) { return a < b ? b : a; }

// the charge to the 12-bit code: the charge saturates at the full well (the dark noise
// below zero is the analog signal's, which the black level keeps inside the ADC's
// range), then it is rounded to the nearest code and clipped to the ADC's range
// (truncating the clipped value is the floor of the unclipped one there, and vectorizes)
inline int Code(float e, Terms t) {
  e = Min(e, t.full_well);
  return static_cast<int>(Max(0.0f, Min(t.k * e + t.black + 0.5f, 4095.0f)));
}

inline std::uint8_t Mono8(int y12) { return static_cast<std::uint8_t>(y12 >> 4); }

template <bool kNoise, class Out, class Store>
inline void FromPhotons(std::size_t n, const float* __restrict ph, const float* __restrict gain,
                        const float* __restrict offset, const float* __restrict z, Terms t, Out* __restrict o,
                        Store store) {
  for (std::size_t p = 0; p < n; ++p) {
    const float signal = ph[p] * gain[p];
    float e = signal + t.dark_e + offset[p];
    if constexpr (kNoise) e += __builtin_sqrtf(signal + t.dark_e + t.dark2) * z[p];
    o[p] = store(Code(e, t));
  }
}

template <bool kNoise, class Out, class Store>
inline void FromKept(std::size_t n, const float* __restrict mean_e, const float* __restrict sigma_e,
                     const float* __restrict z, Terms t, Out* __restrict o, Store store) {
  for (std::size_t p = 0; p < n; ++p) {
    float e = mean_e[p];
    if constexpr (kNoise) e += sigma_e[p] * z[p];
    o[p] = store(Code(e, t));
  }
}

void PhotonsToMono8(std::size_t n, const float* photons, const float* gain, const float* offset, const float* z,
                    Terms t, std::uint8_t* mono8) {
  if (z) {
    FromPhotons<true>(n, photons, gain, offset, z, t, mono8, Mono8);
  } else {
    FromPhotons<false>(n, photons, gain, offset, z, t, mono8, Mono8);
  }
}

void PhotonsToY12(std::size_t n, const float* photons, const float* gain, const float* offset, const float* z, Terms t,
                  std::uint16_t* y12) {
  auto store = [](int y) { return static_cast<std::uint16_t>(y); };
  if (z) {
    FromPhotons<true>(n, photons, gain, offset, z, t, y12, store);
  } else {
    FromPhotons<false>(n, photons, gain, offset, z, t, y12, store);
  }
}

void Keep(std::size_t n, const float* __restrict photons, const float* __restrict gain, const float* __restrict offset,
          Terms t, float* __restrict mean_e, float* __restrict sigma_e) {
  for (std::size_t p = 0; p < n; ++p) {
    const float signal = photons[p] * gain[p];
    mean_e[p] = signal + t.dark_e + offset[p];
    sigma_e[p] = __builtin_sqrtf(signal + t.dark_e + t.dark2);
  }
}

void KeptToMono8(std::size_t n, const float* mean_e, const float* sigma_e, const float* z, Terms t,
                 std::uint8_t* mono8) {
  if (z) {
    FromKept<true>(n, mean_e, sigma_e, z, t, mono8, Mono8);
  } else {
    FromKept<false>(n, mean_e, sigma_e, z, t, mono8, Mono8);
  }
}

void KeptToY12(std::size_t n, const float* mean_e, const float* sigma_e, const float* z, Terms t, std::uint16_t* y12) {
  auto store = [](int y) { return static_cast<std::uint16_t>(y); };
  if (z) {
    FromKept<true>(n, mean_e, sigma_e, z, t, y12, store);
  } else {
    FromKept<false>(n, mean_e, sigma_e, z, t, y12, store);
  }
}

void AddWeighted(std::size_t n, const float* __restrict src, float w, float* __restrict acc) {
  for (std::size_t p = 0; p < n; ++p) acc[p] += w * src[p];
}

void LayDrawn(std::size_t n, const std::uint8_t* __restrict rgba, const std::uint16_t* __restrict depth,
              const float* __restrict under, float* __restrict out) {
  for (std::size_t p = 0; p < n; ++p) {
    // a select by bit mask, without a branch (so that the loop vectorizes); each RGBA
    // pixel read as one little-endian word, red its low byte
    std::uint32_t word, d, b;
    __builtin_memcpy(&word, rgba + 4 * p, 4);
    const float drawn = static_cast<float>(word & 0xFFu) * (1.0f / 255.0f);
    __builtin_memcpy(&d, &drawn, 4);
    __builtin_memcpy(&b, &under[p], 4);
    const std::uint32_t m = 0u - static_cast<std::uint32_t>(depth[p] != 0xFFFF);
    const std::uint32_t bits = (d & m) | (b & ~m);
    __builtin_memcpy(&out[p], &bits, 4);
  }
}

// cv::remap's bilinear interpolation of a float image (OpenCV 4.6, imgproc's
// imgwarp.cpp: remapBilinear for CV_32F, which has no vector path) with BORDER_REPLICATE:
// OpenCV's clip() of the four taps to the image, its weights from a 32 × 32 table whose
// entries are the exact products ((32 − f_y) or f_y)((32 − f_x) or f_x) / 1024, and its
// sum in its order; then the product with gain_p, as cv::multiply takes it. Inside the
// image the clip changes no tap, so one formula serves both of OpenCV's paths.
// (as a max of a min, which vectorizes: the same for every x, with size ≥ 1)
inline int Clip(int x, int size) {
  const int below = x < size - 1 ? x : size - 1;
  return below > 0 ? below : 0;
}

void RemapBilinear(std::size_t n, const std::int16_t* __restrict xy, const std::uint16_t* __restrict a,
                   const float* __restrict src, std::size_t src_stride, int src_w, int src_h,
                   const float* __restrict gain, float* __restrict out) {
  const int stride = static_cast<int>(src_stride);  // an image of fewer than 2³¹ pixels
  for (std::size_t p = 0; p < n; ++p) {
    const int sx = xy[2 * p], sy = xy[2 * p + 1];
    const int fx = a[p] & 31, fy = a[p] >> 5;
    const int row0 = Clip(sy, src_h) * stride, row1 = Clip(sy + 1, src_h) * stride;
    const int col0 = Clip(sx, src_w), col1 = Clip(sx + 1, src_w);
    const float w0 = static_cast<float>((32 - fy) * (32 - fx)) * 0x1p-10f;
    const float w1 = static_cast<float>((32 - fy) * fx) * 0x1p-10f;
    const float w2 = static_cast<float>(fy * (32 - fx)) * 0x1p-10f;
    const float w3 = static_cast<float>(fy * fx) * 0x1p-10f;
    const float v = src[row0 + col0] * w0 + src[row0 + col1] * w1 + src[row1 + col0] * w2 + src[row1 + col1] * w3;
    out[p] = v * gain[p];
  }
}

// cv::undistortPoints' iteration (OpenCV 4.6, calib3d's undistort.dispatch.cpp) for a
// block of kLanes points side by side, each lane stopping where that loop stops: its
// operations in its order. For finite points, the terms it adds for models beyond
// Brown–Conrady (rational, thin prism, tilted sensor: zero here) add +0 or multiply by
// 1, which changes no value but a zero's sign; the one such sign that carries on is
// the start x0's, which gets its + 0.0 here too. No division or square root is kept
// behind a condition, so that the lanes' loop vectorizes.
constexpr std::size_t kLanes = 16;

void Undistort(std::size_t n, const double* __restrict uv, const Lens& lens, int max_iterations, double eps_px,
               double* __restrict xy) {
  const double fx = lens.fx, fy = lens.fy, cx = lens.cx, cy = lens.cy;
  const double k1 = lens.k1, k2 = lens.k2, p1 = lens.p1, p2 = lens.p2, k3 = lens.k3;
  const double ifx = 1. / fx, ify = 1. / fy;
  for (std::size_t first = 0; first < n; first += kLanes) {
    const std::size_t m = n - first < kLanes ? n - first : kLanes;
    // a short block repeats its last point in the lanes past it
    alignas(64) double u[kLanes], v[kLanes], xd[kLanes], yd[kLanes], x0[kLanes], y0[kLanes], x[kLanes], y[kLanes];
    alignas(64) long live[kLanes];
    for (std::size_t l = 0; l < kLanes; ++l) {
      const std::size_t p = first + (l < m ? l : m - 1);
      u[l] = uv[2 * p], v[l] = uv[2 * p + 1];
      xd[l] = (u[l] - cx) * ifx, yd[l] = (v[l] - cy) * ify;
      x0[l] = x[l] = xd[l] + 0.0, y0[l] = y[l] = yd[l] + 0.0;
      live[l] = 1;
    }
    for (int j = 0; j < max_iterations; ++j) {
      long any = 0;
      for (std::size_t l = 0; l < kLanes; ++l) {
        const double xj = x[l], yj = y[l];
        double r2 = xj * xj + yj * yj;
        const double icdist = 1 / (1 + ((k3 * r2 + k2) * r2 + k1) * r2);
        const double dx = 2 * p1 * xj * yj + p2 * (r2 + 2 * xj * xj);
        const double dy = p1 * (r2 + 2 * yj * yj) + 2 * p2 * xj * yj;
        const double xn = (x0[l] - dx) * icdist, yn = (y0[l] - dy) * icdist;
        // the reprojection error of (xn, yn), px
        r2 = xn * xn + yn * yn;
        const double r4 = r2 * r2, r6 = r4 * r2;
        const double a1 = 2 * xn * yn, a2 = r2 + 2 * xn * xn, a3 = r2 + 2 * yn * yn;
        const double cdist = 1 + k1 * r2 + k2 * r4 + k3 * r6;
        const double ex = (xn * cdist + p1 * a1 + p2 * a2) * fx + cx - u[l];
        const double ey = (yn * cdist + p1 * a3 + p2 * a1) * fy + cy - v[l];
        const double error = __builtin_sqrt(ex * ex + ey * ey);
        // a negative radial factor gives the distorted coordinates back and stops
        const long go = live[l], negative = icdist < 0, met = error < eps_px;
        const double xs = negative ? xd[l] : xn, ys = negative ? yd[l] : yn;
        x[l] = go ? xs : xj;
        y[l] = go ? ys : yj;
        live[l] = go & (1 - negative) & (1 - met);
        any |= live[l];
      }
      if (!any) break;
    }
    for (std::size_t l = 0; l < m; ++l) xy[2 * (first + l)] = x[l], xy[2 * (first + l) + 1] = y[l];
  }
}

// cvRound's cvtss2si and its packed forms (cvtps2dq) round to nearest even alike; a
// point's cell is counted where it lies in the stored cells, 16, 8 or 4 points at once,
// most groups passing by without a vote. INT_MIN, a float beyond int's range, wraps the
// same in every width.
void HoughVotes(std::size_t n, const float* __restrict xs, const float* __restrict ys, float c, float s, int first,
                int width, int* __restrict votes) {
  std::size_t i = 0;
#if defined(__AVX512F__)
  {
    const __m512 cv = _mm512_set1_ps(c), sv = _mm512_set1_ps(s);
    const __m512i first_v = _mm512_set1_epi32(first), width_v = _mm512_set1_epi32(width), zero = _mm512_setzero_si512();
    alignas(64) int cells[16];
    for (; i + 16 <= n; i += 16) {
      const __m512 v =
          _mm512_add_ps(_mm512_mul_ps(_mm512_loadu_ps(xs + i), cv), _mm512_mul_ps(_mm512_loadu_ps(ys + i), sv));
      // (the masked form of cvtps2dq with every lane: GCC 12 warns on the plain one's undefined start)
      const __m512i k = _mm512_sub_epi32(_mm512_maskz_cvtps_epi32(0xFFFF, v), first_v);
      unsigned inside = _mm512_cmpge_epi32_mask(k, zero) & _mm512_cmplt_epi32_mask(k, width_v);
      if (inside == 0) continue;
      _mm512_store_si512(cells, k);
      for (; inside != 0; inside &= inside - 1) ++votes[cells[__builtin_ctz(inside)]];
    }
  }
#elif defined(__AVX2__)
  {
    const __m256 cv = _mm256_set1_ps(c), sv = _mm256_set1_ps(s);
    const __m256i first_v = _mm256_set1_epi32(first), below = _mm256_set1_epi32(-1), width_v = _mm256_set1_epi32(width);
    alignas(32) int cells[8];
    for (; i + 8 <= n; i += 8) {
      const __m256 v =
          _mm256_add_ps(_mm256_mul_ps(_mm256_loadu_ps(xs + i), cv), _mm256_mul_ps(_mm256_loadu_ps(ys + i), sv));
      const __m256i k = _mm256_sub_epi32(_mm256_cvtps_epi32(v), first_v);
      unsigned inside = static_cast<unsigned>(_mm256_movemask_ps(
          _mm256_castsi256_ps(_mm256_and_si256(_mm256_cmpgt_epi32(k, below), _mm256_cmpgt_epi32(width_v, k)))));
      if (inside == 0) continue;
      _mm256_store_si256(reinterpret_cast<__m256i*>(cells), k);
      for (; inside != 0; inside &= inside - 1) ++votes[cells[__builtin_ctz(inside)]];
    }
  }
#endif
  const __m128 cv = _mm_set1_ps(c), sv = _mm_set1_ps(s);
  const __m128i first_v = _mm_set1_epi32(first), below = _mm_set1_epi32(-1), width_v = _mm_set1_epi32(width);
  alignas(16) int cells[4];
  for (; i + 4 <= n; i += 4) {
    const __m128 v = _mm_add_ps(_mm_mul_ps(_mm_loadu_ps(xs + i), cv), _mm_mul_ps(_mm_loadu_ps(ys + i), sv));
    const __m128i k = _mm_sub_epi32(_mm_cvtps_epi32(v), first_v);
    unsigned inside = static_cast<unsigned>(
        _mm_movemask_ps(_mm_castsi128_ps(_mm_and_si128(_mm_cmpgt_epi32(k, below), _mm_cmplt_epi32(k, width_v)))));
    if (inside == 0) continue;
    _mm_store_si128(reinterpret_cast<__m128i*>(cells), k);
    for (; inside != 0; inside &= inside - 1) ++votes[cells[__builtin_ctz(inside)]];
  }
  for (; i < n; ++i) {
    const int k = static_cast<int>(static_cast<unsigned>(_mm_cvtss_si32(_mm_set_ss(xs[i] * c + ys[i] * s))) -
                                   static_cast<unsigned>(first));
    if (k >= 0 && k < width) ++votes[k];
  }
}

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "LayDrawn reads RGBA pixels as little-endian words");

}  // namespace

extern const Table kTable;
const Table kTable = {PhotonsToMono8, PhotonsToY12,  Keep,          KeptToMono8, KeptToY12,
                      AddWeighted,    LayDrawn,      Undistort,     RemapBilinear, HoughVotes};

}  // namespace twin::vision::pixels::TWIN_PIXEL_LEVEL
