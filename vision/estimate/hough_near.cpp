#include "vision/estimate/hough_near.h"

#include "vision/pixels/pixel_loops.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace twin::vision {
namespace {

// HoughLinesStandard's θ step (HoughLines takes a double, its worker a float) and 1/ρ
const float kStepF = static_cast<float>(kHoughStepRad);
constexpr float kInverseRho = 1.0f;

struct TrigTable {
  std::array<float, kHoughRows> sin{}, cos{};
};

// createTrigTable(numangle, 0, step, irho, ...): the angle summed in float
const TrigTable& Table() {
  static const TrigTable table = [] {
    TrigTable t;
    float ang = 0.0f;
    for (size_t n = 0; n < kHoughRows; ang += kStepF, ++n) {
      t.sin[n] = static_cast<float>(std::sin(static_cast<double>(ang)) * kInverseRho);
      t.cos[n] = static_cast<float>(std::cos(static_cast<double>(ang)) * kInverseRho);
    }
    return t;
  }();
  return table;
}

// one angle row's stored cells r ∈ [lo, hi] of the accumulator
struct Row {
  int lo = 0, hi = -1;
  std::vector<int> votes;
  int At(int r) const { return r >= lo && r <= hi ? votes[static_cast<size_t>(r - lo)] : 0; }
};

struct Found {
  int votes, row, r;
};

// the coordinates of the edge map's non-zero pixels (the votes are counts, so their
// order does not matter), skipping sixteen zeros at a time
void EdgePoints(const cv::Mat& edges, std::vector<float>* xs, std::vector<float>* ys) {
  xs->clear(), ys->clear();
  for (int y = 0; y < edges.rows; ++y) {
    const std::uint8_t* row = edges.ptr<std::uint8_t>(y);
    int x = 0;
    auto add = [&](int col) { xs->push_back(static_cast<float>(col)), ys->push_back(static_cast<float>(y)); };
#if defined(__SSE2__)
    const __m128i zero = _mm_setzero_si128();
    for (; x + 16 <= edges.cols; x += 16) {
      const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + x));
      unsigned set = ~static_cast<unsigned>(_mm_movemask_epi8(_mm_cmpeq_epi8(v, zero))) & 0xFFFFu;
      for (; set != 0; set &= set - 1) add(x + __builtin_ctz(set));
    }
#endif
    for (; x < edges.cols; ++x)
      if (row[x] != 0) add(x);
  }
}

}  // namespace

int HoughRowOf(double phi_rad) {
  double p = std::fmod(phi_rad, CV_PI);
  if (p < 0) p += CV_PI;
  return std::clamp(static_cast<int>(std::lround(p / kHoughStepRad)), 0, kHoughRows) % kHoughRows;
}

double HoughRowAngle(int row) { return static_cast<float>(0.0) + static_cast<float>(row) * kStepF; }

bool HoughLinePasses(const cv::Vec3f& line, cv::Point2d p, double reach_px) {
  const double rho = line[0], phi = line[1];
  return std::abs(p.x * std::cos(phi) + p.y * std::sin(phi) - rho) <= reach_px;
}

namespace {

// the cells of each band row whose line can pass within reach_px of p, one more each
// side for rounding
struct Candidates {
  std::array<int, kHoughRows> lo{}, hi{};
  std::array<bool, kHoughRows> in_band{};
};

Candidates CandidateCells(const std::vector<HoughRows>& bands, cv::Point2d p, double reach_px, int numrho,
                          int offset) {
  Candidates c;
  c.hi.fill(-1);
  for (const HoughRows& band : bands) {
    if (band.first < 0 || band.last >= kHoughRows || band.first > band.last)
      throw std::invalid_argument("HoughLinesNear: a band outside the table's rows");
    for (int n = band.first; n <= band.last; ++n) {
      if (c.in_band[static_cast<size_t>(n)]) throw std::invalid_argument("HoughLinesNear: bands overlap");
      c.in_band[static_cast<size_t>(n)] = true;
      const double phi = HoughRowAngle(n);
      const double rho_p = p.x * std::cos(phi) + p.y * std::sin(phi);
      c.lo[static_cast<size_t>(n)] = std::max(0, static_cast<int>(std::floor(rho_p - reach_px)) + offset - 1);
      c.hi[static_cast<size_t>(n)] = std::min(numrho - 1, static_cast<int>(std::ceil(rho_p + reach_px)) + offset + 1);
    }
  }
  return c;
}

// a row's stored cells: its own and its neighbours' candidate cells, one more each
// side, which is all the local-maximum test reads; the rows with cells, in order
std::vector<int> StoreRows(const Candidates& c, int numrho, std::array<Row, kHoughRows>& rows) {
  std::vector<int> stored;
  for (int m = 0; m < kHoughRows; ++m) {
    Row& row = rows[static_cast<size_t>(m)];
    row.lo = numrho, row.hi = -1;
    for (int k = std::max(0, m - 1); k <= std::min(kHoughRows - 1, m + 1); ++k) {
      if (!c.in_band[static_cast<size_t>(k)] || c.hi[static_cast<size_t>(k)] < c.lo[static_cast<size_t>(k)]) continue;
      row.lo = std::min(row.lo, c.lo[static_cast<size_t>(k)] - 1);
      row.hi = std::max(row.hi, c.hi[static_cast<size_t>(k)] + 1);
    }
    if (row.hi < row.lo) continue;
    row.votes.assign(static_cast<size_t>(row.hi - row.lo + 1), 0);
    stored.push_back(m);
  }
  return stored;
}

// the votes: r = cvRound(j cos + i sin) + (numrho − 1)/2, in float as OpenCV computes
// it; each point's cell, as many at a time as this CPU's vectors hold (pixel_loops.h)
void Vote(const cv::Mat& edges, const std::vector<int>& stored, int offset, std::array<Row, kHoughRows>& rows) {
  std::vector<float> xs, ys;
  EdgePoints(edges, &xs, &ys);
  const TrigTable& table = Table();
  for (int m : stored) {
    Row& row = rows[static_cast<size_t>(m)];
    const float c = table.cos[static_cast<size_t>(m)], s = table.sin[static_cast<size_t>(m)];
    const int first = row.lo - offset, width = row.hi - row.lo + 1;  // the stored cells, without the offset
    pixels::Loops().hough_votes(xs.size(), xs.data(), ys.data(), c, s, first, width, row.votes.data());
  }
}

// findLocalMaximums on the candidate cells, sorted as hough_cmp_gt sorts them: votes,
// then the accumulator index (n + 1)(numrho + 2) + r + 1
std::vector<cv::Vec3f> Peaks(const Candidates& c, const std::array<Row, kHoughRows>& rows, int threshold, int numrho) {
  auto at = [&](int n, int r) {
    if (n < 0 || n >= kHoughRows || r < 0 || r >= numrho) return 0;
    return rows[static_cast<size_t>(n)].At(r);
  };
  std::vector<Found> found;
  for (int n = 0; n < kHoughRows; ++n) {
    if (!c.in_band[static_cast<size_t>(n)]) continue;
    for (int r = c.lo[static_cast<size_t>(n)]; r <= c.hi[static_cast<size_t>(n)]; ++r) {
      const int v = at(n, r);
      if (v > threshold && v > at(n, r - 1) && v >= at(n, r + 1) && v > at(n - 1, r) && v >= at(n + 1, r))
        found.push_back({v, n, r});
    }
  }
  std::sort(found.begin(), found.end(), [](const Found& a, const Found& b) {
    if (a.votes != b.votes) return a.votes > b.votes;
    return a.row != b.row ? a.row < b.row : a.r < b.r;
  });
  std::vector<cv::Vec3f> lines;
  lines.reserve(found.size());
  for (const Found& f : found) {
    const float rho = (static_cast<float>(f.r) - static_cast<float>(numrho - 1) * 0.5f) * 1.0f;
    lines.emplace_back(rho, static_cast<float>(HoughRowAngle(f.row)), static_cast<float>(f.votes));
  }
  return lines;
}

}  // namespace

std::vector<cv::Vec3f> HoughLinesNear(const cv::Mat& edges, int threshold, const std::vector<HoughRows>& bands,
                                      cv::Point2d p, double reach_px) {
  CV_Assert(edges.type() == CV_8UC1);
  const int numrho = cvRound(((edges.cols + edges.rows) * 2 + 1) / 1.0f);
  const int offset = (numrho - 1) / 2;
  const Candidates candidates = CandidateCells(bands, p, reach_px, numrho, offset);
  std::array<Row, kHoughRows> rows;
  const std::vector<int> stored = StoreRows(candidates, numrho, rows);
  Vote(edges, stored, offset, rows);
  return Peaks(candidates, rows, threshold, numrho);
}

}  // namespace twin::vision
