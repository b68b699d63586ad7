// The camera sensor's sub-frames: their instants and weights, their boxes, which
// renderer draws each, and the exposures begun and finished (camera_sensor.h); the
// image they form is camera_image.cpp's.
#include "vision/camera/camera_sensor.h"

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
#include "vision/camera/subframes.h"
#include "vision/pixels/pixel_loops.h"

namespace twin::vision {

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

cv::Mat CameraSensor::ExposeFrame(const std::vector<rig::Pose>& poses, double trigger_s, std::uint32_t noise_offset,
                                  bool deferred) {
  BeginExposure(poses, trigger_s, noise_offset, deferred);
  return FinishExposure();
}

void CameraSensor::BeginExposeDeferred(const std::vector<rig::Pose>& poses, double trigger_s,
                                       std::uint32_t noise_offset) {
  BeginExposure(poses, trigger_s, noise_offset, true);
}

// the sub-frames' moving boxes and their union
void CameraSensor::PlanSubframes(const std::vector<rig::Pose>& poses) {
  const int n = static_cast<int>(poses.size());
  Pending& p = pending_;
  p.boxes.clear();
  p.all = {optics_.view.width_px, optics_.view.height_px, -1, -1};
  for (int i = 0; i < n; ++i) {
    const auto [ju, jv] = Jitter(i, n);
    p.boxes.push_back(renderer_.MovingBox(poses[static_cast<size_t>(i)], ju, jv));
    const Renderer::PixelBox& b = p.boxes.back();
    p.all = {std::min(p.all.col0, b.col0), std::min(p.all.row0, b.row0), std::max(p.all.col1, b.col1),
             std::max(p.all.row1, b.row1)};
  }
}

// the helper's copy of the renderer draws the sub-frames it drew ahead (DrawAhead),
// then every other one of the rest from the second on, while this thread draws the
// others (and first readies the sum). helper_slot_[i]: the helper's slot of sub-frame
// i, or −1 for this thread's. The exposures take the helper's two halves of slots in
// turn, so that the next one's can be drawn ahead while this one's are read
void CameraSensor::HandToHelper(const std::vector<rig::Pose>& poses) {
  const int n = static_cast<int>(poses.size());
  Pending& p = pending_;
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
  if (!helper_) return;
  std::vector<RenderProcess::Job> jobs;
  for (int i = static_cast<int>(ahead) + 1; i < n; i += 2) {
    const auto [ju, jv] = Jitter(i, n);
    helper_slot_[static_cast<size_t>(i)] = base + static_cast<int>(ahead + jobs.size());
    jobs.push_back({poses[static_cast<size_t>(i)], ju, jv, p.boxes[static_cast<size_t>(i)]});
  }
  if (!jobs.empty()) p.helper_ticket = helper_->Start(jobs, static_cast<size_t>(base) + ahead);
}

// each of this thread's sub-frames' boxes composed into a buffer of its own
void CameraSensor::DrawOwnSubframes(const std::vector<rig::Pose>& poses) {
  const int n = static_cast<int>(poses.size());
  subframe_boxes_.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    if (helper_slot_[static_cast<size_t>(i)] >= 0) continue;
    const auto [ju, jv] = Jitter(i, n);
    const Renderer::PixelBox& box = pending_.boxes[static_cast<size_t>(i)];
    std::vector<float>& out = subframe_boxes_[static_cast<size_t>(i)];
    out.resize(static_cast<size_t>(box.col1 - box.col0 + 1) * static_cast<size_t>(box.row1 - box.row0 + 1));
    renderer_.ComposeMoving(poses[static_cast<size_t>(i)], ju, jv, box, out.data(),
                            static_cast<size_t>(box.col1 - box.col0 + 1));
  }
}

void CameraSensor::BeginExposure(const std::vector<rig::Pose>& poses, double trigger_s, std::uint32_t noise_offset,
                                 bool deferred) {
  using Clock = std::chrono::steady_clock;
  assert(!pending_.active && "an exposure is finished before the next begins");
  const Clock::time_point start = Clock::now();
  deferred_.frame = cv::Mat();  // the last deferred frame's photons are about to go
  deferred_.lens = cv::Rect();
  Pending& p = pending_;
  p.active = true;
  p.deferred = deferred;
  p.noise_offset = noise_offset;
  p.weights = SubframeWeights(static_cast<int>(poses.size()), trigger_s);
  // Σ_i w_i I_i, pixel by pixel in the order i = 0, 1, ...: outside every sub-frame's
  // moving box I_i is the static layer, so that sum is kept while the weights (the
  // light) stay the same; inside the boxes' union it is summed afresh
  PlanSubframes(poses);
  HandToHelper(poses);
  const Renderer::PixelBox& all = p.all;
  // the output pixels the boxes reach through the lens (without a blur, which spreads
  // every pixel)
  p.output = optics_.blur_sigma_px == 0 && all.col1 >= all.col0 ? OutputRegion(all) : cv::Rect();
  p.render_s = 0;
  if (p.weights != static_weights_) {
    const Clock::time_point t = Clock::now();
    KeepStatic(p.weights);
    p.render_s += std::chrono::duration<double>(Clock::now() - t).count();
  } else {
    UndoLastBoxes(BoxRect(all), p.output);
  }
  float* acc = wide_.ptr<float>();
  const int width = optics_.view.width_px;
  for (int r = all.row0; r <= all.row1; ++r)
    std::fill(acc + static_cast<size_t>(r) * width + all.col0, acc + static_cast<size_t>(r) * width + all.col1 + 1,
              0.0f);
  const Clock::time_point render_start = Clock::now();
  DrawOwnSubframes(poses);
  const Clock::time_point end = Clock::now();
  p.render_s += std::chrono::duration<double>(end - render_start).count();
  p.elapsed_s = std::chrono::duration<double>(end - start).count();
}

cv::Mat CameraSensor::FinishExposure() {
  using Clock = std::chrono::steady_clock;
  assert(pending_.active && "an exposure begun");
  Pending& p = pending_;
  p.active = false;
  const Clock::time_point start = Clock::now();
  double render_s = p.render_s;
  if (p.helper_ticket) helper_->Wait(*p.helper_ticket);  // not what DrawAhead started since
  render_s += std::chrono::duration<double>(Clock::now() - start).count();
  SumSubframes();
  last_union_ = p.all;
  const cv::Mat frame = FrameFromSum();
  timing_.render_s += render_s;
  timing_.sensor_s += p.elapsed_s + std::chrono::duration<double>(Clock::now() - start).count() - render_s;
  // the helper's copy of the renderer is made once this one has drawn a frame: the copy
  // then holds this frame's static layers and compiled shaders as they are
  if (wants_helper_ && !helper_) {
    // two exposures' slots (BeginExposure)
    if (!rig_->helper)
      rig_->helper = std::make_unique<RenderProcess>(renderer_, 2 * static_cast<size_t>(p.weights.size()));
    helper_ = rig_->helper.get();
  }
  return frame;
}


}  // namespace twin::vision
