#include "engine/loop/run_warnings.h"

#include <cstdio>

#include "engine/loop/delay_bounds.h"
#include "vision/optics/calibration.h"

namespace twin::engine {

std::vector<std::string> BenchViewWarnings(const LoopConfig& c) {
  if (!c.vision_sensing()) return {};
  const vision::Calibration camera = vision::Calibration::Ideal(c.camera);
  const rig::Bodies& g = c.vision.geometry;
  const double travel_m = g.rail_half_length_m - g.rail.overhang_m;
  const struct {
    const char* what;
    cv::Vec3d p_W;
  } points[] = {{"the pivot at the travel's left end", {-travel_m, 0, 0}},
                {"the pivot at the travel's centre", {0, 0, 0}},
                {"the pivot at the travel's right end", {travel_m, 0, 0}},
                {"the upright rod's tip", {0, g.rod.length_m, 0}}};
  const int w = vision::CameraConfig::kWidthPx, h = vision::CameraConfig::kHeightPx;
  std::string out;
  for (const auto& [what, p_W] : points) {
    // the pinhole's image: a polynomial distortion folds points far outside back in
    const cv::Vec3d p = camera.R * p_W + camera.t;
    const double u = camera.K(0, 0) * p[0] / p[2] + camera.K(0, 2), v = camera.K(1, 1) * p[1] / p[2] + camera.K(1, 2);
    if (p[2] > 0 && u >= 0 && u <= w - 1 && v >= 0 && v <= h - 1) continue;
    char line[160];
    if (p[2] > 0) {
      std::snprintf(line, sizeof line, "%s (x = %.3g m, y = %.3g m) at (%.0f, %.0f) px", what, p_W[0], p_W[1], u, v);
    } else {
      std::snprintf(line, sizeof line, "%s (x = %.3g m, y = %.3g m) behind the camera", what, p_W[0], p_W[1]);
    }
    out += (out.empty() ? "" : "; ") + std::string(line);
  }
  if (out.empty()) return {};
  return {"the bench is not all in the camera's " + std::to_string(w) + "×" + std::to_string(h) + " view: " + out +
          "; frames with the bench there will lack a detection"};
}

std::vector<std::string> RunWarnings(const LoopConfig& config) {
  std::vector<std::string> warnings = DelayBoundWarnings(config);
  for (std::string& w : BenchViewWarnings(config)) warnings.push_back(std::move(w));
  return warnings;
}

}  // namespace twin::engine
