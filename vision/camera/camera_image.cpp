// The camera sensor's image formation (camera_sensor.h): the sub-frames' weighted sum,
// the lens (remap, vignetting, blur), the kept static sums and the EMVA 1288
// conversion, whole or on demand (Convert).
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
#include "vision/pixels/pixel_loops.h"
#include "vision/camera/subframes.h"

namespace twin::vision {
namespace {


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
  last_digitized_ = Digitized::kWhole;
  last_noise_offset_ = noise_offset;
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
  last_digitized_ = Digitized::kKept;
  last_noise_offset_ = noise_offset;
  cv::Mat frame(CameraConfig::kHeightPx, CameraConfig::kWidthPx, CV_8UC1);
  const SensorModel::PixelRect changed = LastChanged();
  sensor_.DigitizeKept(photons_.ptr<float>(), static_mean_e_, static_sigma_e_, changed, Normals(noise_offset),
                       camera_.exposure_s, frame.ptr<std::uint8_t>(),
                       SensorModel::PixelRect{0, 0, CameraConfig::kWidthPx, CameraConfig::kHeightPx});
  return frame;
}

cv::Mat CameraSensor::LastFrame12() const {
  cv::Mat y12(CameraConfig::kHeightPx, CameraConfig::kWidthPx, CV_16UC1);
  switch (last_digitized_) {
    case Digitized::kWhole:
      sensor_.Digitize12(photons_.ptr<float>(), Normals(last_noise_offset_), camera_.exposure_s, y12.ptr<std::uint16_t>());
      return y12;
    case Digitized::kKept:
      sensor_.DigitizeKept12(photons_.ptr<float>(), static_mean_e_, static_sigma_e_, LastChanged(),
                             Normals(last_noise_offset_), camera_.exposure_s, y12.ptr<std::uint16_t>());
      return y12;
    case Digitized::kNone: break;
  }
  throw std::logic_error("CameraSensor::LastFrame12: no whole frame formed since the last exposure");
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


// acc += w_i · (sub-frame i's render inside its box, the static layer outside it) over
// the boxes' union, in the order i = 0, 1, ...
void CameraSensor::SumSubframes() {
  const Pending& p = pending_;
  const int n = static_cast<int>(p.weights.size());
  const Renderer::PixelBox& all = p.all;
  const int width = optics_.view.width_px;
  float* acc = wide_.ptr<float>();
  const pixels::Table& loops = pixels::Loops();
  for (int i = 0; i < n; ++i) {
    const auto [ju, jv] = Jitter(i, n);
    const Renderer::PixelBox& box = p.boxes[static_cast<size_t>(i)];
    const std::vector<float>& layer = renderer_.StaticLayer(ju, jv);
    const int slot = helper_slot_[static_cast<size_t>(i)];
    const float* img =
        slot >= 0 ? helper_->Output(static_cast<size_t>(slot)) : subframe_boxes_[static_cast<size_t>(i)].data();
    const size_t box_w = static_cast<size_t>(box.col1 - box.col0 + 1);
    const float w = p.weights[static_cast<size_t>(i)];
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
}

// the frame from the sum: through the lens and digitized, or (deferred) left for
// Convert to do as its pixels are read
cv::Mat CameraSensor::FrameFromSum() {
  const Pending& p = pending_;
  if (optics_.blur_sigma_px > 0) return Form(p.noise_offset);
  // the output pixels the boxes reached through the lens; the others hold the kept
  // static image
  last_output_ = p.output;
  if (!p.deferred) {
    Lens(wide_, last_output_, photons_);
    return DigitizeKept(p.noise_offset);
  }
  // the lens too on demand (Convert), pixel by pixel as here: the pixels no one reads
  // keep older photons, which the next frame's UndoLastBoxes or Lens replaces
  last_digitized_ = Digitized::kNone;
  cv::Mat frame = cv::Mat::zeros(CameraConfig::kHeightPx, CameraConfig::kWidthPx, CV_8UC1);
  deferred_.frame = frame;
  deferred_.noise_offset = p.noise_offset;
  deferred_.converted.assign(CameraConfig::kHeightPx, {0, 0});
  deferred_.lens = last_output_;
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
