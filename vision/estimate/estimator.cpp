#include "vision/estimate/estimator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace twin::vision {

Estimator::Estimator(const Calibration& calibration, const rig::Bodies& geometry, const EstimatorConfig& config)
    : calib_(calibration), geometry_(geometry), config_(config) {
  // a band across the cart body, below the pivot and above the rail
  const double y_top = -0.015, y_bottom = geometry.cart.top_above_pivot_m - geometry.cart.height_m + 0.01;
  band_top_ = static_cast<int>(std::ceil(calib_.Project({0, y_top, 0}).v));
  band_bottom_ = static_cast<int>(std::floor(calib_.Project({0, y_bottom, 0}).v));
  band_top_ = std::clamp(band_top_, 0, CameraConfig::kHeightPx - 1);
  band_bottom_ = std::clamp(band_bottom_, band_top_, CameraConfig::kHeightPx - 1);
}

std::optional<std::pair<double, double>> Estimator::CartEdges(const cv::Mat& frame) const {
  cv::Mat profile, background;
  Need(cv::Rect(0, band_top_, frame.cols, band_bottom_ + 1 - band_top_));
  cv::reduce(frame.rowRange(band_top_, band_bottom_ + 1), profile, 0, cv::REDUCE_AVG, CV_32F);
  // the background without the cart: a closing wider than the cart removes it (and any
  // narrower dark thing) and keeps the slow fall-off of light and vignetting, so the
  // cart is found against what surrounds it, not against the image's brightest column
  const int cart_px = static_cast<int>(std::ceil(geometry_.cart.width_m * calib_.K(0, 0) / calib_.depth_m()));
  cv::morphologyEx(profile, background, cv::MORPH_CLOSE, cv::Mat::ones(1, 2 * cart_px + 1, CV_8U), cv::Point(-1, -1), 1,
                   cv::BORDER_REPLICATE);
  cv::divide(profile, cv::max(background, 1.0f), profile);
  const float* p = profile.ptr<float>();
  const int w = profile.cols;
  double lo = 0, hi = 0;
  cv::minMaxLoc(profile, &lo, &hi);
  if (lo > 0.7) return std::nullopt;  // nothing darker than 70 % of its surroundings: no cart in view
  const double level = 0.5 * (lo + 1.0);
  // the widest dark run
  int best_l = -1, best_r = -1;
  for (int i = 0; i < w;) {
    if (p[i] >= level) {
      ++i;
      continue;
    }
    int j = i;
    while (j + 1 < w && p[j + 1] < level) ++j;
    if (j - i > best_r - best_l) {
      best_l = i;
      best_r = j;
    }
    i = j + 1;
  }
  if (best_l <= 0 || best_r >= w - 1) return std::nullopt;  // cut by the image border
  // half-contrast crossings between neighbouring columns
  const double left = (best_l - 1) + (p[best_l - 1] - level) / (p[best_l - 1] - p[best_l]);
  const double right = best_r + (p[best_r] - level) / (p[best_r] - p[best_r + 1]);
  return std::make_pair(left, right);
}

std::optional<cv::Rect> Estimator::RodRegion(const Detection& det, double center, double margin) const {
  // the rod's sweep over the expected angles
  double u0 = det.pivot.u, u1 = det.pivot.u, v0 = det.pivot.v, v1 = det.pivot.v;
  for (int i = 0; i <= 8; ++i) {
    const double phi = center - margin + 2 * margin * i / 8.0;
    const Pixel tip = calib_.Project(
        {det.alpha_m - geometry_.rod.length_m * std::sin(phi), geometry_.rod.length_m * std::cos(phi), 0.0});
    u0 = std::min(u0, tip.u), u1 = std::max(u1, tip.u), v0 = std::min(v0, tip.v), v1 = std::max(v1, tip.v);
  }
  const int pad = 6;
  // rows just above the pivot, where the rod leaves the cart
  const double cart_top_v = calib_.Project({det.alpha_m, 0.01, 0.0}).v;
  cv::Rect roi(static_cast<int>(std::floor(u0)) - pad, static_cast<int>(std::floor(v0)) - pad, 0, 0);
  roi.width = static_cast<int>(std::ceil(u1)) + pad - roi.x;
  roi.height = static_cast<int>(std::floor(cart_top_v)) - 2 - roi.y;
  roi &= cv::Rect(0, 0, CameraConfig::kWidthPx, CameraConfig::kHeightPx);
  if (roi.width < 8 || roi.height < 8) return std::nullopt;
  return roi;
}

double Estimator::RodEndContrast(const cv::Mat& frame, const Detection& det, double theta) const {
  // mean brightness just past the tip minus along the rod, sampled on the line at θ
  // through the pivot: a rod ends at its length, a line on the wall behind it does not
  auto mean = [&](double from, double to) {
    double sum = 0;
    int n = 0;
    for (int i = 0; i < 12; ++i) {
      const double s_m = geometry_.rod.length_m * (from + (to - from) * (i + 0.5) / 12);
      const Pixel p = calib_.Project({det.alpha_m - s_m * std::sin(theta), s_m * std::cos(theta), 0.0});
      const int u = static_cast<int>(std::lround(p.u)), v = static_cast<int>(std::lround(p.v));
      if (u < 0 || v < 0 || u >= frame.cols || v >= frame.rows) continue;
      Need(cv::Rect(u, v, 1, 1));
      sum += frame.at<std::uint8_t>(v, u);
      ++n;
    }
    return n > 0 ? sum / n : std::numeric_limits<double>::quiet_NaN();
  };
  const double along = mean(0.15, 0.9), beyond = mean(1.04, 1.2);
  return std::isnan(beyond) ? -along : beyond - along;
}

std::vector<double> Estimator::LineWorldAngles(const std::vector<cv::Vec2d>& lines, const cv::Rect& roi) const {
  // (ρ, φ): the line's normal; its direction is (−sin φ, cos φ). Two points of each
  // line, through the calibration in one call (each point is undistorted alone)
  std::vector<cv::Point2d> px;
  px.reserve(2 * lines.size());
  for (const cv::Vec2d& l : lines) {
    const double rho = l[0], phi = l[1];
    const cv::Point2d a(roi.x + rho * std::cos(phi), roi.y + rho * std::sin(phi));
    px.push_back(a);
    px.emplace_back(a.x - 100.0 * std::sin(phi), a.y + 100.0 * std::cos(phi));
  }
  std::vector<cv::Point2d> w;
  calib_.PixelsToPlane(px, &w);
  std::vector<double> angles(lines.size());
  for (size_t i = 0; i < lines.size(); ++i) {
    cv::Point2d w0 = w[2 * i], w1 = w[2 * i + 1];
    if (w1.y < w0.y) std::swap(w0, w1);  // pointing up the rod
    angles[i] = std::atan2(-(w1.x - w0.x), w1.y - w0.y);
  }
  return angles;
}

double Estimator::RowWorldAngle(int row, const cv::Rect& roi, const Detection& det) const {
  // the line at the row's reported angle through the pivot
  const double phi = HoughRowAngle(row);
  const double pu = det.pivot.u - roi.x, pv = det.pivot.v - roi.y;
  return LineWorldAngles({{pu * std::cos(phi) + pv * std::sin(phi), phi}}, roi)[0];
}

std::vector<HoughRows> Estimator::HoughBands(const cv::Rect& roi, const Detection& det, double center,
                                             double margin) const {
  // A line HoughAngle takes passes within reach_px of the pivot and has its world angle
  // within margin of center. Along the table's rows the world angle of the line through
  // the pivot is monotonic (a perspective map of a pencil of lines; the lens bends it a
  // little), wrapping once, at horizontal lines. So the rows that can hold such a line
  // are one arc of the row circle (row 359 neighbours row 0, the same orientation),
  // found from the projected rod at center ± limit and checked at its ends: the rows
  // just outside must be outside the limit. kGuardRad covers a line's distance from
  // the pivot (its world angle differs from its row's through-pivot line by under
  // 1e-3 rad for 10 px at the shipped lens).
  constexpr double kGuardRad = 0.05;
  const double limit = margin + kGuardRad;
  if (std::abs(center) + limit >= 1.3) return {};  // reaching for horizontal lines: every row
  const double L = geometry_.rod.length_m;
  auto row_of = [&](double theta) {
    const Pixel tip = calib_.Project({det.alpha_m - L * std::sin(theta), L * std::cos(theta), 0.0});
    return HoughRowOf(std::atan2(-(tip.u - det.pivot.u), tip.v - det.pivot.v));
  };
  auto wrap = [](int d) { return ((d % kHoughRows) + kHoughRows + kHoughRows / 2) % kHoughRows - kHoughRows / 2; };
  const int mid = row_of(center);
  const int d1 = wrap(row_of(center - limit) - mid), d2 = wrap(row_of(center + limit) - mid);
  int lo = std::min(d1, d2), hi = std::max(d1, d2);
  if (lo > 0 || hi < 0) return {};
  auto row = [&](int d) { return ((mid + d) % kHoughRows + kHoughRows) % kHoughRows; };
  auto inside = [&](int d) { return std::abs(RowWorldAngle(row(d), roi, det) - center) <= limit; };
  while (hi - lo < kHoughRows - 2 && inside(hi + 1)) ++hi;
  while (hi - lo < kHoughRows - 2 && inside(lo - 1)) --lo;
  if (hi - lo >= kHoughRows - 2) return {};
  // the arc as rows of the table
  const int first = row(lo), last = row(hi);
  if (first <= last) return {{first, last}};
  return {{0, last}, {first, kHoughRows - 1}};
}

std::optional<double> Estimator::HoughAngle(const cv::Mat& frame, const cv::Rect& roi, const Detection& det,
                                            double center, double margin) const {
  cv::Mat edges;
  Need(roi);  // Canny reads a region of a larger image as a whole image of its own
  cv::Canny(frame(roi), edges, config_.canny_low, config_.canny_high, 3, true);
  // the rod's edges pass the pivot at its radius: other lines (the wall's clutter, the
  // cart's edges) do not; of the strongest few that do, the rod is the one that ends
  // where the rod ends (a cable on the wall behind the pivot runs on)
  const double scale = calib_.K(0, 0) / calib_.depth_m();
  const double reach_px = geometry_.rod.diameter_m / 2 * scale + 4.0;
  const cv::Point2d pivot(det.pivot.u - roi.x, det.pivot.v - roi.y);
  // the standard Hough transform: deterministic, lines ordered by votes; with a known
  // angle range, only the lines near the pivot in the rows that can hold the rod
  std::vector<cv::Vec3f> lines;
  const std::vector<HoughRows> bands = HoughBands(roi, det, center, margin);
  if (bands.empty()) {
    cv::HoughLines(edges, lines, 1.0, kHoughStepRad, config_.hough_threshold);
  } else {
    lines = HoughLinesNear(edges, config_.hough_threshold, bands, pivot, reach_px);
  }
  std::vector<cv::Vec2d> passing;  // (ρ, φ), in the order of the votes
  for (const cv::Vec3f& l : lines)
    if (HoughLinePasses(l, pivot, reach_px)) passing.emplace_back(l[0], l[1]);
  const std::vector<double> angles = LineWorldAngles(passing, roi);
  std::optional<double> best;
  double best_contrast = -std::numeric_limits<double>::infinity();
  int candidates = 0;
  for (const double th : angles) {
    if (std::abs(th - center) > margin) continue;
    const double contrast = RodEndContrast(frame, det, th);
    if (contrast > best_contrast) best = th, best_contrast = contrast;
    if (++candidates == kHoughCandidates) break;
  }
  return best;
}

std::optional<std::pair<double, int>> Estimator::RefinedAngle(const cv::Mat& frame, const Detection& det,
                                                              double theta) const {
  // in each image row the rod crosses, the centroid of its darkness against the
  // local background; then a least-squares line through them in the rail plane
  const double scale = calib_.K(0, 0) / calib_.depth_m();           // px per metre near the rail plane
  const double dir_u = -std::sin(theta), dir_v = -std::cos(theta);  // up the rod, in the image
  const double length_px = geometry_.rod.length_m * scale;
  const double half_px = geometry_.rod.diameter_m / 2 * scale / std::max(0.3, std::abs(dir_v)) + 4.0;
  std::vector<cv::Point2d> points;
  const int r_first = static_cast<int>(std::ceil(det.pivot.v + 0.06 * length_px * dir_v));
  const int r_last = static_cast<int>(std::floor(det.pivot.v + (length_px - 4.0) * dir_v));
  for (int r = std::max(r_first, r_last); r >= std::max(0, std::min(r_first, r_last)); --r) {
    // the rod's expected image in this row, through the calibration (it curves with the lens)
    const double s_m = (r - det.pivot.v) / dir_v / scale;
    const Pixel on = calib_.Project({det.alpha_m - s_m * std::sin(theta), s_m * std::cos(theta), 0.0});
    const double uc = on.u + (r - on.v) * dir_u / dir_v;
    const int c0 = static_cast<int>(std::floor(uc - half_px)), c1 = static_cast<int>(std::ceil(uc + half_px));
    if (c0 < 2 || c1 > frame.cols - 3 || r >= frame.rows) continue;
    Need(cv::Rect(c0 - 2, r, c1 - c0 + 5, 1));
    const std::uint8_t* row = frame.ptr<std::uint8_t>(r);
    const double background = 0.25 * (row[c0 - 2] + row[c0 - 1] + row[c1 + 1] + row[c1 + 2]);
    double sw = 0, su = 0;
    for (int c = c0; c <= c1; ++c) {
      const double w = std::max(0.0, background - row[c]);
      sw += w;
      su += w * c;
    }
    if (sw < 100.0) continue;  // no rod in this row
    points.emplace_back(su / sw, static_cast<double>(r));
  }
  if (points.size() < 20) return std::nullopt;
  std::vector<cv::Point2d> plane;
  if (!calib_.PixelsToPlane(points, &plane)) return std::nullopt;
  std::vector<cv::Point2f> on_plane(plane.begin(), plane.end());
  cv::Vec4f line;
  cv::fitLine(on_plane, line, cv::DIST_L2, 0, 1e-6, 1e-6);
  double dx = line[0], dy = line[1];
  if (dy < 0) dx = -dx, dy = -dy;  // pointing up the rod
  return std::make_pair(std::atan2(-dx, dy), static_cast<int>(points.size()));
}

std::optional<Detection> Estimator::Estimate(const cv::Mat& frame, const PixelDemand& demand) {
  CV_Assert(frame.type() == CV_8UC1 && frame.cols == CameraConfig::kWidthPx && frame.rows == CameraConfig::kHeightPx);
  demand_ = &demand;
  struct Forget {
    const PixelDemand*& demand;
    ~Forget() { demand = nullptr; }
  } forget{demand_};  // on every return
  const auto edges = CartEdges(frame);
  if (!edges) return std::nullopt;
  Detection det;
  const double v_band = 0.5 * (band_top_ + band_bottom_);
  // the cart is a box: off the camera's axis its silhouette's inner edge is the back
  // edge of the side face it shows (z = −depth), the outer one the front face's (z = 0)
  std::vector<cv::Point2d> front, back;
  const std::vector<cv::Point2d> px = {{edges->first, v_band}, {edges->second, v_band}};
  const std::vector<cv::Point2d> rays = calib_.Undistort(px);
  if (!calib_.NormalizedToPlane(rays, &front) || !calib_.NormalizedToPlane(rays, &back, -geometry_.cart.depth_m))
    return std::nullopt;
  const double half = geometry_.cart.width_m / 2, camera_x = calib_.Centre()[0];
  const double guess = 0.5 * (front[0].x + front[1].x);
  const double left = camera_x < guess - half ? back[0].x : front[0].x;
  const double right = camera_x > guess + half ? back[1].x : front[1].x;
  det.alpha_m = 0.5 * (left + right);
  det.pivot = calib_.Project({det.alpha_m, 0.0, 0.0});
  // the rod: Hough in the region the expected angles sweep, then sub-pixel
  const double center = last_theta_.value_or(0.0);
  const double margin = last_theta_ ? config_.roi_margin_rad : config_.max_angle_rad;
  const std::optional<cv::Rect> roi = RodRegion(det, center, margin);
  if (!roi) return std::nullopt;
  const std::optional<double> rough = HoughAngle(frame, *roi, det, center, margin);
  if (!rough) return std::nullopt;
  const auto refined = RefinedAngle(frame, det, *rough);
  if (!refined) return std::nullopt;
  det.theta_rad = refined->first;
  det.rod_rows = refined->second;
  det.tip = calib_.Project({det.alpha_m - geometry_.rod.length_m * std::sin(det.theta_rad),
                            geometry_.rod.length_m * std::cos(det.theta_rad), 0.0});
  last_theta_ = det.theta_rad;
  return det;
}

StateEstimate VelocityByDifference::Update(double t_s, double alpha_m, double theta_rad) {
  StateEstimate s{alpha_m, theta_rad, 0.0, 0.0};
  if (has_last_ && t_s > t_) {
    s.alpha_dot_mps = (alpha_m - alpha_) / (t_s - t_);
    s.theta_dot_radps = (theta_rad - theta_) / (t_s - t_);
  }
  has_last_ = true;
  t_ = t_s, alpha_ = alpha_m, theta_ = theta_rad;
  return s;
}

}  // namespace twin::vision
