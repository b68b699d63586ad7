#include "vision/camera_sensor.h"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <stdexcept>
#include <utility>

#include "engine/core/field_text.h"
#include "vision/pixel_loops.h"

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
cv::Rect BoxRect(const Renderer::PixelBox& box) {
  return {box.col0, box.row0, box.col1 - box.col0 + 1, box.row1 - box.row0 + 1};
}

// src's pixels of `from` outside `keep` into dst: the bands above and below keep, and
// left and right of it
void CopyOutside(const cv::Mat& src, cv::Mat& dst, const cv::Rect& from, const cv::Rect& keep) {
  if (from.empty()) return;
  const cv::Rect in = from & keep;
  auto copy = [&](const cv::Rect& r) {
    if (!r.empty()) src(r).copyTo(dst(r));
  };
  if (in.empty()) return copy(from);
  const int in_bottom = in.y + in.height, in_right = in.x + in.width;
  copy({from.x, from.y, from.width, in.y - from.y});
  copy({from.x, in_bottom, from.width, from.y + from.height - in_bottom});
  copy({from.x, in.y, in.x - from.x, in.height});
  copy({in_right, in.y, from.x + from.width - in_right, in.height});
}

}  // namespace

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

CameraSensor::CameraSensor(const CameraConfig& camera, const LightConfig& light, const rig::Bodies& geometry,
                           std::vector<float> normal_table, int render_threads)
    : CameraSensor(camera, light, geometry, std::make_shared<const std::vector<float>>(std::move(normal_table)),
                   render_threads) {}

CameraSensor::CameraSensor(const CameraConfig& camera, const LightConfig& light, const rig::Bodies& geometry,
                           NormalDraws normal_table, int render_threads)
    : camera_(camera),
      light_(light),
      rig_(TakeRig(camera, light, geometry, &rig_key_, &reused_rig_)),
      optics_(rig_->optics),
      renderer_(rig_->renderer),
      sensor_(rig_->sensor),
      table_(std::move(normal_table)) {
  if (!table_ || table_->size() < static_cast<size_t>(CameraConfig::kWidthPx) * CameraConfig::kHeightPx) {
    throw std::invalid_argument("the noise table must hold at least one frame of draws");
  }
  if (render_threads < 1 || render_threads > 2) throw std::invalid_argument("render_threads must be 1 or 2");
  wants_helper_ = render_threads == 2 && SubframeOffsets().size() > 1;
  if (wants_helper_) {
    if (const std::string why = RenderProcess::Obstacle(); !why.empty()) throw RenderError(why);
  }
  wide_.create(optics_.view.height_px, optics_.view.width_px, CV_32F);
  photons_.create(CameraConfig::kHeightPx, CameraConfig::kWidthPx, CV_32F);
  static_photons_.create(CameraConfig::kHeightPx, CameraConfig::kWidthPx, CV_32F);
}

std::vector<double> CameraSensor::SubframeOffsets() const {
  const int n = camera_.motion_blur ? std::max(1, camera_.subframes) : 1;
  std::vector<double> t;
  for (int i = 0; i < n; ++i) t.push_back(camera_.exposure_s * (i + 0.5) / n);
  return t;
}

std::vector<float> CameraSensor::SubframeWeights(int subframes, double trigger_s) const {
  // photons per unit radiance factor in each sub-frame's part of the exposure
  const double rate = camera_.PhotonRatePerPx(light_);
  const double slice_s = camera_.exposure_s / static_cast<double>(subframes);
  std::vector<float> w(static_cast<size_t>(subframes));
  for (int i = 0; i < subframes; ++i) {
    const double t0 = trigger_s + slice_s * static_cast<double>(i);
    w[static_cast<size_t>(i)] = static_cast<float>(rate * light_.RelativeExposure(t0, t0 + slice_s));
  }
  return w;
}

void CameraSensor::Lens(const cv::Mat& render, const cv::Rect& roi, cv::Mat& out) const {
  // distortion (the remap) and vignetting of the output pixels in roi
  if (roi.empty()) return;
  if (optics_.remap) {
    // cv::remap(render, out(roi), map_u(roi), map_v(roi), INTER_LINEAR, BORDER_REPLICATE),
    // then cv::multiply(out(roi), cos4(roi), out(roi)), in their bits (pixel_loops.h)
    CV_Assert(render.type() == CV_32F && out.type() == CV_32F);
    const pixels::Table& loops = pixels::Loops();
    for (int r = roi.y; r < roi.y + roi.height; ++r) {
      loops.remap_bilinear(static_cast<size_t>(roi.width), optics_.map_xy.ptr<std::int16_t>(r) + 2 * roi.x,
                           optics_.map_a.ptr<std::uint16_t>(r) + roi.x, render.ptr<float>(), render.step1(),
                           render.cols, render.rows, optics_.cos4.ptr<float>(r) + roi.x, out.ptr<float>(r) + roi.x);
    }
    return;
  }
  render(roi).copyTo(out(roi));
  cv::Mat part = out(roi);
  cv::multiply(part, optics_.cos4(roi), part);
}

cv::Rect CameraSensor::OutputRegion(const Renderer::PixelBox& box) const {
  // the output tiles whose render taps (bilinear: one pixel around) touch the box
  cv::Rect roi;
  for (const Optics::Tile& t : optics_.tiles) {
    if (t.u1 + 1 >= box.col0 && t.u0 - 1 <= box.col1 && t.v1 + 1 >= box.row0 && t.v0 - 1 <= box.row1)
      roi = roi.empty() ? t.out : (roi | t.out);
  }
  return roi;
}

const float* CameraSensor::Normals(std::uint32_t noise_offset) const {
  // each frame reads the table contiguously from its own offset
  return table_->data() + noise_offset % (table_->size() - photons_.total() + 1);
}

cv::Mat CameraSensor::Digitize(std::uint32_t noise_offset) {
  cv::Mat frame(CameraConfig::kHeightPx, CameraConfig::kWidthPx, CV_8UC1);
  sensor_.Digitize(photons_.ptr<float>(), Normals(noise_offset), camera_.exposure_s, frame.ptr<std::uint8_t>());
  return frame;
}

cv::Mat CameraSensor::Form(std::uint32_t noise_offset) {
  // the lens (distortion, blur, vignetting) and the sensor on the summed render
  const cv::Rect all(0, 0, CameraConfig::kWidthPx, CameraConfig::kHeightPx);
  if (optics_.blur_sigma_px > 0) {
    // the blur before vignetting
    if (optics_.remap) {
      cv::remap(wide_, photons_, optics_.map_xy, optics_.map_a, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    } else {
      wide_.copyTo(photons_);
    }
    cv::GaussianBlur(photons_, photons_, cv::Size(0, 0), optics_.blur_sigma_px, optics_.blur_sigma_px,
                     cv::BORDER_REPLICATE);
    cv::multiply(photons_, optics_.cos4, photons_);
  } else {
    Lens(wide_, all, photons_);
  }
  return Digitize(noise_offset);
}

SensorModel::PixelRect CameraSensor::LastChanged() const {
  return {last_output_.x, last_output_.y, last_output_.x + last_output_.width, last_output_.y + last_output_.height};
}

cv::Mat CameraSensor::DigitizeKept(std::uint32_t noise_offset) {
  // the output pixels the moving boxes reached come from their photons, the others
  // from the kept static image's conversion terms
  cv::Mat frame(CameraConfig::kHeightPx, CameraConfig::kWidthPx, CV_8UC1);
  const SensorModel::PixelRect changed = LastChanged();
  sensor_.DigitizeKept(photons_.ptr<float>(), static_mean_e_, static_sigma_e_, changed, Normals(noise_offset),
                       camera_.exposure_s, frame.ptr<std::uint8_t>(),
                       SensorModel::PixelRect{0, 0, CameraConfig::kWidthPx, CameraConfig::kHeightPx});
  return frame;
}

void CameraSensor::KeepStatic(const std::vector<float>& weights) {
  // Σ_i w_i of the static layers, in the order i = 0, 1, ...
  const int n = static_cast<int>(weights.size());
  static_sum_.create(wide_.size(), CV_32F);
  static_sum_.setTo(0.0f);
  float* sum = static_sum_.ptr<float>();
  for (int i = 0; i < n; ++i) {
    const auto [ju, jv] = Jitter(i, n);
    const std::vector<float>& layer = renderer_.StaticLayer(ju, jv);
    pixels::Loops().add_weighted(layer.size(), layer.data(), weights[static_cast<size_t>(i)], sum);
  }
  static_weights_ = weights;
  static_sum_.copyTo(wide_);
  // and the static image through the lens, kept too (not with a blur, which spreads
  // every pixel: then each frame goes through the lens whole)
  if (optics_.blur_sigma_px == 0) {
    Lens(static_sum_, cv::Rect(0, 0, CameraConfig::kWidthPx, CameraConfig::kHeightPx), static_photons_);
    static_photons_.copyTo(photons_);
    sensor_.Keep(static_photons_.ptr<float>(), camera_.exposure_s, &static_mean_e_, &static_sigma_e_);
  }
}

void CameraSensor::UndoLastBoxes(const cv::Rect& next_union, const cv::Rect& next_output) {
  CopyOutside(static_sum_, wide_, BoxRect(last_union_), next_union);
  if (optics_.blur_sigma_px == 0) CopyOutside(static_photons_, photons_, last_output_, next_output);
}

cv::Mat CameraSensor::Expose(const std::vector<rig::Pose>& poses, double trigger_s, std::uint32_t noise_offset) {
  return ExposeFrame(poses, trigger_s, noise_offset, false);
}

cv::Mat CameraSensor::ExposeDeferred(const std::vector<rig::Pose>& poses, double trigger_s,
                                     std::uint32_t noise_offset) {
  return ExposeFrame(poses, trigger_s, noise_offset, true);
}

void CameraSensor::DrawAhead(const std::vector<rig::Pose>& first_poses) {
  const int n = static_cast<int>(SubframeOffsets().size());
  if (!helper_ || first_poses.empty() || !ahead_.empty() || static_cast<int>(first_poses.size()) >= n) return;
  std::vector<RenderProcess::Job> jobs;
  for (int i = 0; i < static_cast<int>(first_poses.size()); ++i) {
    const auto [ju, jv] = Jitter(i, n);
    const rig::Pose& pose = first_poses[static_cast<size_t>(i)];
    jobs.push_back({pose, ju, jv, renderer_.MovingBox(pose, ju, jv)});
  }
  // into the next exposure's half of the slots: an exposure begun may still read its own
  ahead_ticket_ = helper_->Start(jobs, static_cast<size_t>(next_half_ * n));
  ahead_ = first_poses;
}

double CameraSensor::Convert(const cv::Rect& region) {
  const cv::Rect r = region & cv::Rect(0, 0, CameraConfig::kWidthPx, CameraConfig::kHeightPx);
  if (r.empty() || deferred_.frame.empty()) return 0.0;
  // the clock is read only once a row has pixels to convert: most of the estimator's
  // demands fall on pixels an earlier one converted
  std::optional<std::chrono::steady_clock::time_point> start;
  const SensorModel::PixelRect changed = LastChanged();
  const cv::Rect& lens = deferred_.lens;
  auto convert = [&](int row, int from, int to) {
    if (from >= to) return;
    if (!start) start = std::chrono::steady_clock::now();
    // the lens of these pixels first, where FinishExposure left it to the pixels read
    if (row >= lens.y && row < lens.y + lens.height) {
      const int a = std::max(from, lens.x), b = std::min(to, lens.x + lens.width);
      if (a < b) Lens(wide_, cv::Rect(a, row, b - a, 1), photons_);
    }
    sensor_.DigitizeKept(photons_.ptr<float>(), static_mean_e_, static_sigma_e_, changed,
                         Normals(deferred_.noise_offset), camera_.exposure_s, deferred_.frame.ptr<std::uint8_t>(),
                         SensorModel::PixelRect{from, row, to, row + 1});
  };
  for (int row = r.y; row < r.y + r.height; ++row) {
    // a row's converted columns stay one run: a part apart from it converts the gap too
    auto& [first, second] = deferred_.converted[static_cast<size_t>(row)];
    const int from = r.x, to = r.x + r.width;
    if (first == second) {
      convert(row, from, to);
      first = from, second = to;
      continue;
    }
    convert(row, std::min(from, first), first);
    convert(row, second, std::max(to, second));
    first = std::min(first, from), second = std::max(second, to);
  }
  if (!start) return 0.0;
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - *start).count();
  timing_.sensor_s += s;
  return s;
}

cv::Mat CameraSensor::ExposeFrame(const std::vector<rig::Pose>& poses, double trigger_s, std::uint32_t noise_offset,
                                  bool deferred) {
  BeginExposure(poses, trigger_s, noise_offset, deferred);
  return FinishExposure();
}

void CameraSensor::BeginExposeDeferred(const std::vector<rig::Pose>& poses, double trigger_s,
                                       std::uint32_t noise_offset) {
  BeginExposure(poses, trigger_s, noise_offset, true);
}

void CameraSensor::BeginExposure(const std::vector<rig::Pose>& poses, double trigger_s, std::uint32_t noise_offset,
                                 bool deferred) {
  using Clock = std::chrono::steady_clock;
  assert(!pending_.active && "an exposure is finished before the next begins");
  const Clock::time_point start = Clock::now();
  deferred_.frame = cv::Mat();  // the last deferred frame's photons are about to go
  deferred_.lens = cv::Rect();
  const int n = static_cast<int>(poses.size());
  Pending& p = pending_;
  p.active = true;
  p.deferred = deferred;
  p.noise_offset = noise_offset;
  p.weights = SubframeWeights(n, trigger_s);
  const std::vector<float>& weights = p.weights;
  // Σ_i w_i I_i, pixel by pixel in the order i = 0, 1, ...: outside every sub-frame's
  // moving box I_i is the static layer, so that sum is kept while the weights (the
  // light) stay the same; inside the boxes' union it is summed afresh
  std::vector<Renderer::PixelBox>& boxes = p.boxes;
  boxes.clear();
  Renderer::PixelBox& all = p.all;
  all = {optics_.view.width_px, optics_.view.height_px, -1, -1};
  for (int i = 0; i < n; ++i) {
    const auto [ju, jv] = Jitter(i, n);
    boxes.push_back(renderer_.MovingBox(poses[static_cast<size_t>(i)], ju, jv));
    all = {std::min(all.col0, boxes.back().col0), std::min(all.row0, boxes.back().row0),
           std::max(all.col1, boxes.back().col1), std::max(all.row1, boxes.back().row1)};
  }
  // the helper's copy of the renderer draws the sub-frames it drew ahead (DrawAhead),
  // then every other one of the rest from the second on, while this thread draws the
  // others (and first readies the sum). helper_slot_[i]: the helper's slot of
  // sub-frame i, or −1 for this thread's. The exposures take the helper's two halves
  // of slots in turn, so that the next one's can be drawn ahead while this one's are read
  const int base = next_half_ * n;
  next_half_ = 1 - next_half_;
  size_t ahead = 0;
  p.helper_ticket.reset();
  if (!ahead_.empty()) {
    if (ahead_.size() <= poses.size() && std::equal(ahead_.begin(), ahead_.end(), poses.begin())) {
      ahead = ahead_.size();
      p.helper_ticket = ahead_ticket_;
    } else {
      helper_->Wait(ahead_ticket_);  // drawn for other poses: its slots are free again once drawn
    }
    ahead_.clear();
  }
  helper_slot_.assign(static_cast<size_t>(n), -1);
  for (size_t i = 0; i < ahead; ++i) helper_slot_[i] = base + static_cast<int>(i);
  if (helper_) {
    std::vector<RenderProcess::Job> jobs;
    for (int i = static_cast<int>(ahead) + 1; i < n; i += 2) {
      const auto [ju, jv] = Jitter(i, n);
      helper_slot_[static_cast<size_t>(i)] = base + static_cast<int>(ahead + jobs.size());
      jobs.push_back({poses[static_cast<size_t>(i)], ju, jv, boxes[static_cast<size_t>(i)]});
    }
    if (!jobs.empty()) p.helper_ticket = helper_->Start(jobs, static_cast<size_t>(base) + ahead);
  }
  // the output pixels the boxes reach through the lens (without a blur, which spreads
  // every pixel)
  p.output = optics_.blur_sigma_px == 0 && all.col1 >= all.col0 ? OutputRegion(all) : cv::Rect();
  const cv::Rect& output = p.output;
  double& render_s = p.render_s;
  render_s = 0;
  if (weights != static_weights_) {
    const Clock::time_point t = Clock::now();
    KeepStatic(weights);
    render_s += std::chrono::duration<double>(Clock::now() - t).count();
  } else {
    UndoLastBoxes(BoxRect(all), output);
  }
  float* acc = wide_.ptr<float>();
  const int width = optics_.view.width_px;
  for (int r = all.row0; r <= all.row1; ++r)
    std::fill(acc + static_cast<size_t>(r) * width + all.col0, acc + static_cast<size_t>(r) * width + all.col1 + 1,
              0.0f);
  // each sub-frame's box composed into a buffer of its own (the helper's into memory
  // shared with it)
  const Clock::time_point render_start = Clock::now();
  subframe_boxes_.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    if (helper_slot_[static_cast<size_t>(i)] >= 0) continue;
    const auto [ju, jv] = Jitter(i, n);
    const Renderer::PixelBox& box = boxes[static_cast<size_t>(i)];
    std::vector<float>& out = subframe_boxes_[static_cast<size_t>(i)];
    out.resize(static_cast<size_t>(box.col1 - box.col0 + 1) * static_cast<size_t>(box.row1 - box.row0 + 1));
    renderer_.ComposeMoving(poses[static_cast<size_t>(i)], ju, jv, box, out.data(),
                            static_cast<size_t>(box.col1 - box.col0 + 1));
  }
  const Clock::time_point end = Clock::now();
  render_s += std::chrono::duration<double>(end - render_start).count();
  p.elapsed_s = std::chrono::duration<double>(end - start).count();
}

cv::Mat CameraSensor::FinishExposure() {
  using Clock = std::chrono::steady_clock;
  assert(pending_.active && "an exposure begun");
  Pending& p = pending_;
  p.active = false;
  const Clock::time_point start = Clock::now();
  const int n = static_cast<int>(p.weights.size());
  const std::vector<float>& weights = p.weights;
  const std::vector<Renderer::PixelBox>& boxes = p.boxes;
  const Renderer::PixelBox& all = p.all;
  const std::uint32_t noise_offset = p.noise_offset;
  const int width = optics_.view.width_px;
  float* acc = wide_.ptr<float>();
  double render_s = p.render_s;
  if (p.helper_ticket) helper_->Wait(*p.helper_ticket);  // not what DrawAhead started since
  render_s += std::chrono::duration<double>(Clock::now() - start).count();
  const pixels::Table& loops = pixels::Loops();
  for (int i = 0; i < n; ++i) {
    const auto [ju, jv] = Jitter(i, n);
    const Renderer::PixelBox& box = boxes[static_cast<size_t>(i)];
    const std::vector<float>& layer = renderer_.StaticLayer(ju, jv);
    const int slot = helper_slot_[static_cast<size_t>(i)];
    const float* img =
        slot >= 0 ? helper_->Output(static_cast<size_t>(slot)) : subframe_boxes_[static_cast<size_t>(i)].data();
    const size_t box_w = static_cast<size_t>(box.col1 - box.col0 + 1);
    const float w = weights[static_cast<size_t>(i)];
    // acc += w · (the render inside this sub-frame's box, the static layer outside it)
    auto add = [&](const float* src, size_t from, size_t to) { loops.add_weighted(to - from, src, w, acc + from); };
    for (int r = all.row0; r <= all.row1; ++r) {
      const size_t row = static_cast<size_t>(r) * width;
      if (r < box.row0 || r > box.row1) {
        add(layer.data() + row + all.col0, row + all.col0, row + all.col1 + 1);
        continue;
      }
      add(layer.data() + row + all.col0, row + all.col0, row + box.col0);
      add(img + static_cast<size_t>(r - box.row0) * box_w, row + box.col0, row + box.col1 + 1);
      add(layer.data() + row + box.col1 + 1, row + box.col1 + 1, row + all.col1 + 1);
    }
  }
  last_union_ = all;
  cv::Mat frame;
  if (optics_.blur_sigma_px > 0) {
    frame = Form(noise_offset);
  } else {
    // the output pixels the boxes reached through the lens; the others hold the kept
    // static image
    last_output_ = p.output;
    if (p.deferred) {
      // the lens too on demand (Convert), pixel by pixel as here: the pixels no one
      // reads keep older photons, which the next frame's UndoLastBoxes or Lens replaces
      frame = cv::Mat::zeros(CameraConfig::kHeightPx, CameraConfig::kWidthPx, CV_8UC1);
      deferred_.frame = frame;
      deferred_.noise_offset = noise_offset;
      deferred_.converted.assign(CameraConfig::kHeightPx, {0, 0});
      deferred_.lens = last_output_;
    } else {
      Lens(wide_, last_output_, photons_);
      frame = DigitizeKept(noise_offset);
    }
  }
  timing_.render_s += render_s;
  timing_.sensor_s += p.elapsed_s + std::chrono::duration<double>(Clock::now() - start).count() - render_s;
  // the helper's copy of the renderer is made once this one has drawn a frame: the copy
  // then holds this frame's static layers and compiled shaders as they are
  if (wants_helper_ && !helper_) {
    // two exposures' slots (BeginExposure)
    if (!rig_->helper) rig_->helper = std::make_unique<RenderProcess>(renderer_, 2 * static_cast<size_t>(n));
    helper_ = rig_->helper.get();
  }
  return frame;
}

cv::Mat CameraSensor::ExposeBoard(const CheckerboardTarget& board, const cv::Matx33d& R_CB, const cv::Vec3d& t_CB,
                                  double trigger_s, std::uint32_t noise_offset) {
  deferred_.frame = cv::Mat();
  // a static target: the sub-frames only antialias, so use enough of them
  const std::vector<float> weights = SubframeWeights(kBoardSamples, trigger_s);
  static_weights_.clear();  // the bench's kept sums no longer stand in wide_ and photons_
  wide_.setTo(0.0f);
  float* acc = wide_.ptr<float>();
  for (int i = 0; i < kBoardSamples; ++i) {
    const auto [ju, jv] = Jitter(i, kBoardSamples);
    const std::vector<float>& img = renderer_.RenderBoard(board, R_CB, t_CB, ju, jv);
    pixels::Loops().add_weighted(img.size(), img.data(), weights[static_cast<size_t>(i)], acc);
  }
  return Form(noise_offset);
}

}  // namespace twin::vision
