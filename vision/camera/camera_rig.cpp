// The camera's rig (camera_sensor.h): what its configuration alone makes (the optics'
// maps, the sensor's fixed pattern, the renderer), the pool of each thread's idle
// rigs, and the normal draws of the temporal noise.
#include <opencv2/imgproc.hpp>
#include <string>
#include <utility>

#include "engine/core/field_text.h"
#include "vision/camera/camera_sensor.h"
#include "vision/pixels/pixel_loops.h"

namespace twin::vision {

NormalDraws NormalTable(core::Rng& rng) {
  std::vector<float> table(1u << 19);
  for (float& x : table) x = static_cast<float>(rng.Normal());
  return std::make_shared<const std::vector<float>>(std::move(table));
}

// 16 × 16 output tiles and the range of render pixels each reads
std::vector<CameraSensor::Optics::Tile> CameraSensor::Tiles(const cv::Mat& map_u, const cv::Mat& map_v) {
  constexpr int kTile = 16;
  std::vector<CameraSensor::Optics::Tile> tiles;
  for (int r = 0; r < map_u.rows; r += kTile) {
    for (int c = 0; c < map_u.cols; c += kTile) {
      CameraSensor::Optics::Tile t;
      t.out = cv::Rect(c, r, std::min(kTile, map_u.cols - c), std::min(kTile, map_u.rows - r));
      double u0, u1, v0, v1;
      cv::minMaxLoc(map_u(t.out), &u0, &u1);
      cv::minMaxLoc(map_v(t.out), &v0, &v1);
      t.u0 = static_cast<float>(u0), t.u1 = static_cast<float>(u1), t.v0 = static_cast<float>(v0),
      t.v1 = static_cast<float>(v1);
      tiles.push_back(t);
    }
  }
  return tiles;
}

CameraSensor::Optics CameraSensor::MakeOptics(const CameraConfig& camera, const LightConfig& light) {
  const int w = CameraConfig::kWidthPx, h = CameraConfig::kHeightPx;
  const Calibration truth = Calibration::Ideal(camera);
  // the undistorted normalized directions of the pixels, row-major
  std::vector<cv::Point2d> px;
  px.reserve(static_cast<size_t>(w) * static_cast<size_t>(h));
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) px.emplace_back(c, r);
  const std::vector<cv::Point2d> n = truth.Undistort(px);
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
    cv::Mat u(h, w, CV_32F), v(h, w, CV_32F);
    for (int r = 0; r < h; ++r)
      for (int c = 0; c < w; ++c) u.at<float>(r, c) = static_cast<float>(c), v.at<float>(r, c) = static_cast<float>(r);
    o.tiles = Tiles(u, v);
    return o;
  }
  // a render wide enough for every output pixel plus a margin for the bilinear taps
  constexpr int kMargin = 3;
  o.view.fx_px = fx;
  o.view.cx_px = std::ceil(-x0 * fx) + kMargin;
  o.view.cy_px = std::ceil(-y0 * fx) + kMargin;
  o.view.width_px = static_cast<int>(o.view.cx_px + std::ceil(x1 * fx)) + kMargin + 1;
  o.view.height_px = static_cast<int>(o.view.cy_px + std::ceil(y1 * fx)) + kMargin + 1;
  cv::Mat map_u(h, w, CV_32F), map_v(h, w, CV_32F);
  for (size_t i = 0; i < n.size(); ++i) {
    map_u.at<float>(static_cast<int>(i)) = static_cast<float>(fx * n[i].x + o.view.cx_px);
    map_v.at<float>(static_cast<int>(i)) = static_cast<float>(fx * n[i].y + o.view.cy_px);
  }
  o.tiles = Tiles(map_u, map_v);
  // in the fixed point cv::remap turns float maps into on every call, done once
  cv::convertMaps(map_u, map_v, o.map_xy, o.map_a, CV_16SC2);
  return o;
}

CameraSensor::Rig::Rig(const CameraConfig& camera, const LightConfig& light, const rig::Bodies& geometry)
    : optics(MakeOptics(camera, light)),
      sensor(camera.sensor, CameraConfig::kWidthPx, CameraConfig::kHeightPx),
      renderer(camera, geometry, optics.view, light) {}

CameraSensor::Rig::~Rig() = default;

// the rigs of this thread's ended sensors, the last given last; a few, since each
// holds a GL context and some 10 MB of maps and layers
struct CameraSensor::RigPool {
  static constexpr size_t kIdle = 2;
  std::vector<std::pair<std::string, std::unique_ptr<Rig>>> idle;
  RigCounts counts;
  bool left_to_process_end = false;
  ~RigPool() {
#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
    if (!left_to_process_end) return;
    for (auto& entry : idle) {
      entry.second->helper.reset();  // its second renderer ended and waited for, as the destructor would
      static_cast<void>(entry.second.release());
    }
#endif
  }
};

CameraSensor::RigPool& CameraSensor::ThreadPool() {
  thread_local RigPool pool;
  return pool;
}

RigCounts CameraSensor::ThreadRigCounts() { return ThreadPool().counts; }

void CameraSensor::LeaveRigsToProcessEnd() { ThreadPool().left_to_process_end = true; }

std::unique_ptr<CameraSensor::Rig> CameraSensor::TakeRig(const CameraConfig& camera, const LightConfig& light,
                                                         const rig::Bodies& geometry, std::string* key, bool* reused) {
  char rail[40];  // drawn, but not a key of the bodies
  std::snprintf(rail, sizeof rail, "%a", geometry.rail_half_length_m);
  *key =
      core::FieldText::Of(camera) + '|' + core::FieldText::Of(light) + '|' + core::FieldText::Of(geometry) + '|' + rail;
  RigPool& pool = ThreadPool();
  for (size_t i = pool.idle.size(); i-- > 0;) {
    if (pool.idle[i].first != *key) continue;
    std::unique_ptr<Rig> rig = std::move(pool.idle[i].second);
    pool.idle.erase(pool.idle.begin() + static_cast<std::ptrdiff_t>(i));
    ++pool.counts.reused;
    *reused = true;
    return rig;
  }
  ++pool.counts.made;
  *reused = false;
  return std::make_unique<Rig>(camera, light, geometry);
}

// a sensor that ends gives its rig to its thread's pool
CameraSensor::~CameraSensor() {
  if (helper_ && (!ahead_.empty() || pending_.active)) {
    try {
      helper_->Wait();  // the rig's next sensor finds its helper idle
    } catch (const RenderError&) {
      rig_->helper.reset();  // ended: the next sensor makes another
    }
  }
  RigPool& pool = ThreadPool();
  pool.idle.emplace_back(std::move(rig_key_), std::move(rig_));
  if (pool.idle.size() > RigPool::kIdle) pool.idle.erase(pool.idle.begin());
}

}  // namespace twin::vision
