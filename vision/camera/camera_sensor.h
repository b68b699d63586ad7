// The camera: renders of the bench summed over the exposure (motion blur; each
// sub-frame with its own sub-pixel jitter, which also antialiases edges), each weighted
// by the light's exposure integral over its part of the exposure (flicker), turned into
// photons per pixel and digitized by the EMVA 1288 sensor model (sensor_model.h):
//
//   μ_p = Φ · Σ_i I_i ∫_{t_i}^{t_i+1} E(t) dt / E0      Φ = CameraConfig::PhotonRatePerPx
//
// with I the rendered radiance factor (reflectance) in [0, 1]. Optics: with distortion
// the pinhole render covers a wider field (every output pixel's undistorted direction,
// plus a margin, so no black border) and one precomputed cv::remap (bilinear) moves it
// to the distorted image: output pixel (u, v) samples the render at K' Undistort(u, v);
// then cos⁴ of the chief ray's angle scales the photons (natural vignetting) and the
// lens's blur (defocus and diffraction, CameraConfig::BlurSigmaPx) is a Gaussian
// filter, applied when its σ exceeds kMinBlurSigmaPx (below it the pixel's own
// aperture, σ = 0.29 px, dominates). The temporal noise's normal draws come from a
// table the caller fills from its random stream (so vision needs no generator of its
// own); each frame reads it contiguously from an offset the caller draws.
//
// Cost, not result: the static bodies' sub-frames (renderer.h: StaticLayer), their
// weighted sum and that sum through the lens are kept while the light's weights repeat;
// each frame sums afresh only the union of the moving bodies' boxes, in the same order,
// and sends through the lens only the output tiles that read it, so the frame is the
// one the whole computation gives, bit for bit (with a blur, the whole frame goes
// through the lens). ExposeDeferred sends a frame's pixels through the lens and
// converts them only as a consumer asks for them (Convert): in the loop the estimator
// reads about a fifth of the frame.
//
// Cost, not result: the optics' maps, the renderer (its GL context, compiled shaders
// and static layers, most of a run's set-up) and the sensor's fixed pattern
// (PRNU and DSNU, drawn from the camera's pattern_seed) are the camera's rig, a
// function of the camera, the light and the bodies alone. A sensor that ends gives its
// rig to its thread's pool, and the next sensor made on that thread with the same
// configuration (equal core::FieldText of all three) takes it instead of making one:
// the bench's rollouts share rigs so. What the renderer draws does not depend on what
// it drew before (renderer.h), so a frame is the same bit for bit either way.
//
// Cost, not result: with render_threads = 2 a copy of the rig's renderer in a process of
// its own (render_process.h: llvmpipe draws one scene at a time in a process) draws
// every other sub-frame while the caller's thread draws the rest; the copy is made once
// the rig's renderer has drawn the first frame. Each sub-frame's box is summed in the
// order i = 0, 1, ... as before, so the frame is the same bit for bit with one renderer
// or two (renderer.h: a drawing depends on its inputs alone, whichever copy draws it).
#pragma once

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/random.h"
#include "engine/rig/bodies.h"
#include "engine/rig/pose.h"
#include "vision/optics/calibration.h"
#include "vision/optics/camera_model.h"
#include "vision/render/render_process.h"
#include "vision/render/renderer.h"

namespace twin::vision {

// standard normal draws for the temporal noise from the caller's stream: a table
// longer than a frame (2^19 > 659 × 494), read from a random offset each frame
using NormalDraws = std::shared_ptr<const std::vector<float>>;
NormalDraws NormalTable(core::Rng& rng);

// Wall time spent so far in the exposures' renders and in the rest of the image
// formation (sum of sub-frames, remap, blur, vignetting, EMVA 1288), seconds.
struct ExposureTiming {
  double render_s = 0, sensor_s = 0;
};

// The rigs this thread's sensors have made and have taken from the pool.
struct RigCounts {
  std::int64_t made = 0, reused = 0;
};

class CameraSensor {
 public:
  // `normal_table` must hold at least one frame of draws (659 × 494).
  // render_threads: 1, or 2 for a second renderer (in a process of its own) that draws
  // every other sub-frame
  CameraSensor(const CameraConfig& camera, const LightConfig& light, const rig::Bodies& geometry,
               NormalDraws normal_table, int render_threads = 1);
  CameraSensor(const CameraConfig& camera, const LightConfig& light, const rig::Bodies& geometry,
               std::vector<float> normal_table, int render_threads = 1);
  ~CameraSensor();  // gives the rig to this thread's pool
  CameraSensor(const CameraSensor&) = delete;
  CameraSensor& operator=(const CameraSensor&) = delete;
  static RigCounts ThreadRigCounts();
  // the calling thread's idle rigs left to the process's end, which frees their memory
  // anyway, instead of destroying their GL contexts and LLVM's code (their second
  // renderers are still ended and waited for). For a
  // command's last step on the main thread; builds with sanitizers still destroy them
  // (no leak to report).
  static void LeaveRigsToProcessEnd();
  // whether this sensor took its rig from the pool (its shaders compiled, its layers drawn)
  bool reused_rig() const { return reused_rig_; }

  // sub-frame instants relative to the trigger, seconds (one at mid-exposure
  // without motion blur)
  std::vector<double> SubframeOffsets() const;

  // `poses` at SubframeOffsets() after the trigger at `trigger_s` (the light's clock);
  // returns the Mono8 frame.
  cv::Mat Expose(const std::vector<rig::Pose>& poses, double trigger_s, std::uint32_t noise_offset);
  // the sensor's 12-bit codes of the frame Expose gave last (CV_16UC1; its Mono8 pixels
  // are these ⌊/ 16⌋): the same photons and noise draws digitized without the cut.
  // Throws std::logic_error when no whole frame has been formed since the last exposure.
  cv::Mat LastFrame12() const;
  // Expose, but the frame's pixels go through the lens and are converted (EMVA 1288)
  // only when Convert asks for them, so that what no consumer reads is never converted:
  // the lens maps each output pixel alone, and the noise of pixel i is the table's draw
  // at the frame's offset + i, so a pixel converted alone has the bits the whole frame
  // gives it. The frame is valid until the next exposure; pixels not yet converted read
  // 0. With a blur filter the frame is converted whole at once.
  cv::Mat ExposeDeferred(const std::vector<rig::Pose>& poses, double trigger_s, std::uint32_t noise_offset);
  // ExposeDeferred in two halves, for a caller with more to do while the second
  // renderer draws: BeginExposeDeferred draws this thread's sub-frames and hands the
  // others to the second renderer; FinishExposure waits for it and forms the frame.
  // Between the two the caller may do anything but use this sensor (DrawAhead aside).
  // The same frame.
  void BeginExposeDeferred(const std::vector<rig::Pose>& poses, double trigger_s, std::uint32_t noise_offset);
  cv::Mat FinishExposure();
  // With a second renderer, it starts drawing these first sub-frames of the next
  // exposure now, while the caller goes on (with the estimator of the last frame, or
  // with FinishExposure of the exposure begun, whose sub-frames it draws first); the
  // next Expose* whose first poses these are takes them from it (other poses: drawn
  // again). Nothing without a second renderer, with poses drawn ahead already, or with
  // every sub-frame's pose (the exposure is then taken at once). The frames are the
  // same either way.
  void DrawAhead(const std::vector<rig::Pose>& first_poses);
  // converts the pixels of `region` (clipped to the frame) of ExposeDeferred's last
  // frame that are not yet; returns the wall time it took, seconds
  double Convert(const cv::Rect& region);
  // a checkerboard target (calibration), static over the exposure, p_C = R p_B + t,
  // rendered with kBoardSamples jittered samples: the pixel's integral of the light
  // over its area (100 % fill factor). With 16 the integral was coarse enough to move
  // the found corners (0.080 px RMS on the tilted board of the calibration test,
  // against 0.055 px with 64 and with 256), so 64.
  static constexpr int kBoardSamples = 64;
  static constexpr double kMinBlurSigmaPx = 0.25;
  cv::Mat ExposeBoard(const CheckerboardTarget& board, const cv::Matx33d& R_CB, const cv::Vec3d& t_CB, double trigger_s,
                      std::uint32_t noise_offset);

  const CameraConfig& config() const { return camera_; }
  const ExposureTiming& timing() const { return timing_; }

 private:
  struct Optics {
    RenderView view;     // the pinhole render
    bool remap = false;  // distortion: map_xy, map_a from the output pixel into the render
    // output size, in the fixed point cv::convertMaps gives (CV_16SC2: the render pixel;
    // CV_16UC1: its fractions in 32nds, 32 f_v + f_u)
    cv::Mat map_xy, map_a;
    cv::Mat cos4;              // CV_32F, output size: relative illumination
    double blur_sigma_px = 0;  // 0: no blur filter
    struct Tile {
      cv::Rect out;                          // output pixels
      float u0 = 0, u1 = 0, v0 = 0, v1 = 0;  // the render pixels they read
    };
    std::vector<Tile> tiles;
  };
  // what the configuration alone makes (see the top of this file)
  struct Rig {
    Rig(const CameraConfig& camera, const LightConfig& light, const rig::Bodies& geometry);
    ~Rig();
    Optics optics;
    SensorModel sensor;  // with the camera's fixed pattern (PRNU, DSNU)
    Renderer renderer;
    std::unique_ptr<RenderProcess> helper;  // the second renderer, made when first asked for
  };
  struct RigPool;
  static RigPool& ThreadPool();
  static std::unique_ptr<Rig> TakeRig(const CameraConfig& camera, const LightConfig& light, const rig::Bodies& geometry,
                                      std::string* key, bool* reused);
  static Optics MakeOptics(const CameraConfig& camera, const LightConfig& light);
  static std::vector<Optics::Tile> Tiles(const cv::Mat& map_u, const cv::Mat& map_v);
  std::vector<float> SubframeWeights(int subframes, double trigger_s) const;
  void Lens(const cv::Mat& render, const cv::Rect& roi, cv::Mat& out) const;
  cv::Rect OutputRegion(const Renderer::PixelBox& box) const;
  const float* Normals(std::uint32_t noise_offset) const;  // the frame's draws in the table
  cv::Mat Digitize(std::uint32_t noise_offset);
  cv::Mat Form(std::uint32_t noise_offset);
  SensorModel::PixelRect LastChanged() const;  // last_output_
  // the frame from photons_ where the last frame's boxes reached, from the kept static
  // terms elsewhere
  cv::Mat DigitizeKept(std::uint32_t noise_offset);
  // how the last frame was digitized, for LastFrame12: not (or only on demand), from
  // photons_ whole, or from the kept terms outside last_output_
  enum class Digitized { kNone, kWhole, kKept };
  Digitized last_digitized_ = Digitized::kNone;
  std::uint32_t last_noise_offset_ = 0;
  cv::Mat ExposeFrame(const std::vector<rig::Pose>& poses, double trigger_s, std::uint32_t noise_offset, bool deferred);
  void BeginExposure(const std::vector<rig::Pose>& poses, double trigger_s, std::uint32_t noise_offset, bool deferred);
  // BeginExposure's steps: the boxes and their union into pending_, the helper's share of
  // the sub-frames, this thread's own sub-frames drawn
  void PlanSubframes(const std::vector<rig::Pose>& poses);
  void HandToHelper(const std::vector<rig::Pose>& poses);
  void DrawOwnSubframes(const std::vector<rig::Pose>& poses);
  // FinishExposure's steps: the sub-frames summed into wide_, the frame from the sum
  void SumSubframes();
  cv::Mat FrameFromSum();
  void KeepStatic(const std::vector<float>& weights);  // static_sum_, static_photons_ for these weights
  // wide_ and photons_ back to the kept static ones where the last frame changed them
  // and this frame's union of boxes (in wide_) and its output pixels will not write
  void UndoLastBoxes(const cv::Rect& next_union, const cv::Rect& next_output);

  CameraConfig camera_;
  LightConfig light_;
  std::string rig_key_;
  bool reused_rig_ = false;  // before rig_: TakeRig sets it
  std::unique_ptr<Rig> rig_;
  const Optics& optics_;                               // the rig's
  Renderer& renderer_;                                 // the rig's
  const SensorModel& sensor_;                          // the rig's
  NormalDraws table_;                                  // shared: it is never written
  cv::Mat wide_, photons_;                             // CV_32F: render size, output size
  cv::Mat static_sum_;                                 // Σ w_i of the static layers, for static_weights_
  cv::Mat static_photons_;                             // static_sum_ through the lens (without a blur)
  std::vector<float> static_mean_e_, static_sigma_e_;  // and its conversion terms (SensorModel::Keep)
  std::vector<float> static_weights_;
  bool wants_helper_ = false;                       // render_threads = 2, with sub-frames to share
  RenderProcess* helper_ = nullptr;                 // the rig's, once made
  std::vector<rig::Pose> ahead_;                    // the poses it is drawing ahead, in next_half_'s slots
  RenderProcess::Ticket ahead_ticket_ = 0;          // of their request
  int next_half_ = 0;                               // of the helper's slots, for the next exposure
  std::vector<int> helper_slot_;                    // ExposeFrame's: its slot of each sub-frame, or −1
  std::vector<std::vector<float>> subframe_boxes_;  // each sub-frame's moving box, composed
  // the exposure begun and not yet finished (BeginExposure to FinishExposure)
  struct Pending {
    bool active = false, deferred = false;
    std::uint32_t noise_offset = 0;
    std::vector<float> weights;                          // the sub-frames'
    std::vector<Renderer::PixelBox> boxes;               // their moving boxes
    Renderer::PixelBox all{0, 0, -1, -1};                // the boxes' union
    cv::Rect output;                                     // the output pixels it reaches
    double render_s = 0, elapsed_s = 0;                  // so far
    std::optional<RenderProcess::Ticket> helper_ticket;  // the helper's last request for it
  } pending_;
  Renderer::PixelBox last_union_{0, 0, -1, -1};  // the last frame's moving boxes in wide_
  cv::Rect last_output_;                         // and the output pixels they reached
  // ExposeDeferred's last frame: its noise offset and, per row, the columns [first,
  // second) converted so far
  struct Deferred {
    cv::Mat frame;
    std::uint32_t noise_offset = 0;
    std::vector<std::pair<int, int>> converted;
    cv::Rect lens;  // the output pixels whose lens is applied as they are converted
  } deferred_;
  ExposureTiming timing_;
};

}  // namespace twin::vision
