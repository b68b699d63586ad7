#include "vision/camera_sensor.h"

#include <chrono>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace twin::vision {
namespace {
// sub-pixel offsets of sample i of n: a rotated grid for up to 4 samples, the Halton
// (2, 3) sequence beyond (both spread evenly over the pixel, centred on it)
constexpr double kRotatedGrid[4][2] = {{0.125, 0.375}, {-0.375, 0.125}, {-0.125, -0.375}, {0.375, -0.125}};

double Halton(int i, int base) {
  double f = 1.0, r = 0.0;
  for (int k = i; k > 0; k /= base) {
    f /= base;
    r += f * (k % base);
  }
  return r;
}

std::pair<double, double> Jitter(int i, int n) {
  if (n == 1) return {0.0, 0.0};
  if (n <= 4) return {kRotatedGrid[i][0], kRotatedGrid[i][1]};
  // centred exactly: the mean offset of the n samples is zero
  double mu = 0, mv = 0;
  for (int k = 1; k <= n; ++k) mu += Halton(k, 2), mv += Halton(k, 3);
  return {Halton(i + 1, 2) - mu / n, Halton(i + 1, 3) - mv / n};
}
}  // namespace

std::vector<float> NormalTable(core::Rng& rng) {
  std::vector<float> table(1u << 19);
  for (float& x : table) x = static_cast<float>(rng.Normal());
  return table;
}

CameraSensor::Optics CameraSensor::MakeOptics(const CameraConfig& camera, const LightConfig& light) {
  const int w = CameraConfig::kWidthPx, h = CameraConfig::kHeightPx;
  const Calibration truth = Calibration::Ideal(camera);
  std::vector<cv::Point2d> px;
  px.reserve(static_cast<size_t>(w) * h);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) px.emplace_back(u, v);
  const std::vector<cv::Point2d> n = truth.Undistort(px);  // undistorted normalized directions
  Optics o;
  o.remap = false;
  const double sigma = camera.BlurSigmaPx(light);
  o.blur_sigma_px = sigma > kMinBlurSigmaPx ? sigma : 0.0;
  for (double d : camera.distortion) o.remap = o.remap || d != 0.0;
  o.cos4.create(h, w, CV_32F);
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  for (size_t i = 0; i < n.size(); ++i) {
    const double r2 = n[i].x * n[i].x + n[i].y * n[i].y;
    o.cos4.at<float>(static_cast<int>(i)) =
        camera.vignetting ? static_cast<float>(1.0 / ((1.0 + r2) * (1.0 + r2))) : 1.0f;
    x0 = std::min(x0, n[i].x), x1 = std::max(x1, n[i].x), y0 = std::min(y0, n[i].y), y1 = std::max(y1, n[i].y);
  }
  const double fx = camera.fx_px();
  if (!o.remap) {
    o.view = RenderView::Native(camera);
    return o;
  }
  // a render wide enough for every output pixel plus a margin for the bilinear taps
  constexpr int kMargin = 3;
  o.view.fx_px = fx;
  o.view.cx_px = std::ceil(-x0 * fx) + kMargin;
  o.view.cy_px = std::ceil(-y0 * fx) + kMargin;
  o.view.width_px = static_cast<int>(o.view.cx_px + std::ceil(x1 * fx)) + kMargin + 1;
  o.view.height_px = static_cast<int>(o.view.cy_px + std::ceil(y1 * fx)) + kMargin + 1;
  o.map_u.create(h, w, CV_32F);
  o.map_v.create(h, w, CV_32F);
  for (size_t i = 0; i < n.size(); ++i) {
    o.map_u.at<float>(static_cast<int>(i)) = static_cast<float>(fx * n[i].x + o.view.cx_px);
    o.map_v.at<float>(static_cast<int>(i)) = static_cast<float>(fx * n[i].y + o.view.cy_px);
  }
  return o;
}

CameraSensor::CameraSensor(const CameraConfig& camera, const LightConfig& light, const BenchBodies& geometry,
                           std::vector<float> normal_table)
    : camera_(camera),
      light_(light),
      optics_(MakeOptics(camera, light)),
      renderer_(camera, geometry, optics_.view, light),
      sensor_(camera.sensor, CameraConfig::kWidthPx, CameraConfig::kHeightPx),
      table_(std::move(normal_table)) {
  if (table_.size() < static_cast<size_t>(CameraConfig::kWidthPx) * CameraConfig::kHeightPx) {
    throw std::invalid_argument("the noise table must hold at least one frame of draws");
  }
  wide_.create(optics_.view.height_px, optics_.view.width_px, CV_32F);
  photons_.create(CameraConfig::kHeightPx, CameraConfig::kWidthPx, CV_32F);
}

std::vector<double> CameraSensor::SubframeOffsets() const {
  const int n = camera_.motion_blur ? std::max(1, camera_.subframes) : 1;
  std::vector<double> t;
  for (int i = 0; i < n; ++i) t.push_back(camera_.exposure_s * (i + 0.5) / n);
  return t;
}

template <class RenderFn>
cv::Mat CameraSensor::ExposeWith(int subframes, double trigger_s, std::uint32_t noise_offset, RenderFn render) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  double render_s = 0;
  wide_.setTo(0.0f);
  const double rate = camera_.PhotonRatePerPx(light_);
  const double slice_s = camera_.exposure_s / static_cast<double>(subframes);
  float* acc = wide_.ptr<float>();
  const size_t n_wide = wide_.total();
  for (int i = 0; i < subframes; ++i) {
    const auto [ju, jv] = Jitter(i, subframes);
    const Clock::time_point render_start = Clock::now();
    const std::vector<float>& img = render(i, ju, jv);
    render_s += std::chrono::duration<double>(Clock::now() - render_start).count();
    // photons per unit radiance factor in this sub-frame's part of the exposure
    const double t0 = trigger_s + slice_s * static_cast<double>(i);
    const float weight = static_cast<float>(rate * light_.RelativeExposure(t0, t0 + slice_s));
    for (size_t p = 0; p < n_wide; ++p) acc[p] += weight * img[p];
  }
  if (optics_.remap) {
    cv::remap(wide_, photons_, optics_.map_u, optics_.map_v, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  } else {
    wide_.copyTo(photons_);
  }
  if (optics_.blur_sigma_px > 0) {
    cv::GaussianBlur(photons_, photons_, cv::Size(0, 0), optics_.blur_sigma_px, optics_.blur_sigma_px,
                     cv::BORDER_REPLICATE);
  }
  cv::multiply(photons_, optics_.cos4, photons_);
  cv::Mat frame(CameraConfig::kHeightPx, CameraConfig::kWidthPx, CV_8UC1);
  // each frame reads the table contiguously from its own offset
  const size_t offset = noise_offset % (table_.size() - photons_.total() + 1);
  sensor_.Digitize(photons_.ptr<float>(), table_.data() + offset, camera_.exposure_s, frame.ptr<std::uint8_t>());
  timing_.render_s += render_s;
  timing_.sensor_s += std::chrono::duration<double>(Clock::now() - start).count() - render_s;
  return frame;
}

cv::Mat CameraSensor::Expose(const std::vector<BenchPose>& poses, double trigger_s, std::uint32_t noise_offset) {
  return ExposeWith(static_cast<int>(poses.size()), trigger_s, noise_offset,
                    [&](int i, double ju, double jv) -> const std::vector<float>& {
                      return renderer_.Render(poses[static_cast<size_t>(i)], ju, jv);
                    });
}

cv::Mat CameraSensor::ExposeBoard(const CheckerboardTarget& board, const cv::Matx33d& R_CB, const cv::Vec3d& t_CB,
                                  double trigger_s, std::uint32_t noise_offset) {
  // a static target: the sub-frames only antialias, so use enough of them
  return ExposeWith(kBoardSamples, trigger_s, noise_offset,
                    [&](int, double ju, double jv) -> const std::vector<float>& {
                      return renderer_.RenderBoard(board, R_CB, t_CB, ju, jv);
                    });
}

}  // namespace twin::vision
