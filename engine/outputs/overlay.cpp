#include "engine/outputs/overlay.h"

#include <cstdint>
#include <cstdio>
#include <opencv2/imgproc.hpp>

namespace twin::engine {
namespace {

// White text with a dark edge, legible on any part of the frame: the text's coverage,
// spread by one pixel each way (a 3 × 3 maximum) and moved one pixel right and down,
// darkens what lies under it, and the text is drawn over that. (A black copy of the
// text drawn with OpenCV's anti-aliased 2-pixel strokes looks alike and costs about
// ten times as much.)
void EdgedText(cv::Mat& bgr, const std::string& text, const cv::Point& org, double scale) {
  constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, kFont, scale, 1, &baseline);
  const cv::Rect box = cv::Rect(org.x - 2, org.y - size.height - 2, size.width + 6, size.height + baseline + 6) &
                       cv::Rect(0, 0, bgr.cols, bgr.rows);
  if (box.empty()) return;
  cv::Mat cover(box.size(), CV_8UC1, cv::Scalar(0)), edge;
  cv::putText(cover, text, org - box.tl() + cv::Point(1, 1), kFont, scale, cv::Scalar(255), 1, cv::LINE_AA);
  cv::dilate(cover, edge, cv::Mat());
  for (int r = 0; r < box.height; ++r) {
    const std::uint8_t* e = edge.ptr<std::uint8_t>(r);
    std::uint8_t* p = bgr.ptr<std::uint8_t>(box.y + r) + 3 * box.x;
    for (int c = 0; c < 3 * box.width; ++c) p[c] = static_cast<std::uint8_t>(p[c] * (255 - e[c / 3]) / 255);
  }
  cv::putText(bgr, text, org, kFont, scale, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
}

}  // namespace

cv::Mat DrawOverlay(const FrameView& f, const std::string& label, const std::string& status) {
  cv::Mat bgr;
  cv::cvtColor(*f.image, bgr, cv::COLOR_GRAY2BGR);
  const cv::Scalar green(60, 200, 60), red(40, 40, 230);
  const bool found = f.detection && f.detection->has_value();
  if (found) {
    const vision::Detection& d = **f.detection;
    cv::line(bgr, cv::Point2d(d.pivot.u, d.pivot.v), cv::Point2d(d.tip.u, d.tip.v), green, 2, cv::LINE_AA);
    cv::drawMarker(bgr, cv::Point2d(d.pivot.u, d.pivot.v + 20), green, cv::MARKER_TRIANGLE_UP, 16, 2, cv::LINE_AA);
  }
  char line[160];
  std::vector<std::string> text;
  text.push_back(label);
  std::snprintf(line, sizeof line, "t = %.2f s   k = %lld", f.t_s, static_cast<long long>(f.k));
  text.emplace_back(line);
  if (found) {
    std::snprintf(line, sizeof line, "theta est %+.4f  true %+.4f rad", (**f.detection).theta_rad,
                  f.true_pose.pendulum_angle_rad);
  } else {
    std::snprintf(line, sizeof line, "theta est  --      true %+.4f rad", f.true_pose.pendulum_angle_rad);
  }
  text.emplace_back(line);
  std::snprintf(line, sizeof line, "tau_sc %s  tau_ca %s  d %d",
                f.tau_sc_s >= 0 ? (std::to_string(f.tau_sc_s * 1e3).substr(0, 5) + " ms").c_str() : "lost",
                f.tau_ca_s >= 0 ? (std::to_string(f.tau_ca_s * 1e3).substr(0, 4) + " ms").c_str() : "lost", f.d);
  text.emplace_back(line);
  std::snprintf(line, sizeof line, "u %+.3f m/s^2", f.u.size() ? f.u(0) : 0.0);
  text.emplace_back(line);
  int y = 22;
  for (const std::string& s : text) {
    EdgedText(bgr, s, {10, y}, 0.5);
    y += 20;
  }
  if (!found) cv::putText(bgr, "no detection", {10, y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.6, red, 2, cv::LINE_AA);
  if (!status.empty()) {
    cv::putText(bgr, status, {bgr.cols / 2 - 120, bgr.rows / 2}, cv::FONT_HERSHEY_SIMPLEX, 1.1, red, 3, cv::LINE_AA);
  }
  return bgr;
}

}  // namespace twin::engine
