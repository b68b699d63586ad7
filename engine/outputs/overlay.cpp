#include "engine/outputs/overlay.h"

#include <cstdio>
#include <opencv2/imgproc.hpp>

namespace twin::engine {

cv::Mat DrawOverlay(const FrameView& f, const std::string& label, const std::string& status) {
  cv::Mat bgr;
  cv::cvtColor(*f.image, bgr, cv::COLOR_GRAY2BGR);
  const cv::Scalar green(60, 200, 60), red(40, 40, 230), white(255, 255, 255), black(0, 0, 0);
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
    cv::putText(bgr, s, {11, y + 1}, cv::FONT_HERSHEY_SIMPLEX, 0.5, black, 2, cv::LINE_AA);
    cv::putText(bgr, s, {10, y}, cv::FONT_HERSHEY_SIMPLEX, 0.5, white, 1, cv::LINE_AA);
    y += 20;
  }
  if (!found) cv::putText(bgr, "no detection", {10, y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.6, red, 2, cv::LINE_AA);
  if (!status.empty()) {
    cv::putText(bgr, status, {bgr.cols / 2 - 120, bgr.rows / 2}, cv::FONT_HERSHEY_SIMPLEX, 1.1, red, 3, cv::LINE_AA);
  }
  return bgr;
}

}  // namespace twin::engine
