#include "engine/loop/sensing.h"

#include <cassert>
#include <cmath>
#include <deque>
#include <future>
#include <stdexcept>

#include "engine/core/random.h"
#include "engine/loop/compute_time.h"

namespace twin::engine {

void VelocityEstimator::Apply(double t_s, Eigen::VectorXd& x) {
  if (mode_ == VelocityEstimate::kSource) return;
  const Eigen::Vector2d q = x.head<2>();
  Eigen::Vector2d v = Eigen::Vector2d::Zero();
  if (has_last_ && t_s > t_) {
    const double h = t_s - t_;
    const Eigen::Vector2d d = (q - q_) / h;
    const double a = mode_ == VelocityEstimate::kFiltered ? std::exp(-2 * M_PI * cutoff_hz_ * h) : 0.0;
    v = a * v_ + (1 - a) * d;
  }
  has_last_ = true;
  t_ = t_s;
  q_ = q;
  v_ = v;
  x.segment<2>(2) = v;
}

namespace {

using core::SecondsToTicks;

class GroundTruth : public Sensing {
 public:
  GroundTruth(const LoopConfig& config, const SensingConfig& sensing, bool frames_wanted, int render_threads, bool y12)
      : noise_std_(sensing.noise_std),
        processing_(network::MakeDelayModel(sensing.processing_delay)),
        processing_rng_(config.simulation.seed, "sensing/processing"),
        noise_rng_(config.simulation.seed, "sensing/noise"),
        velocity_(sensing.velocity, sensing.velocity_cutoff_hz) {
    if (frames_wanted) camera_ = std::make_unique<VisionPipeline>(config, config.simulation.seed, render_threads);
    if (camera_ && y12) camera_->KeepY12();
  }

  void OnTrigger(LoopState& loop, SampleRecord& s, Tick t_ns) override {
    s.x_measured = s.x_true;
    for (size_t i = 0; i < noise_std_.size(); ++i) {
      if (noise_std_[i] > 0) s.x_measured(static_cast<Eigen::Index>(i)) += noise_rng_.Normal(0.0, noise_std_[i]);
    }
    velocity_.Apply(s.t_s, s.x_measured);
    const network::DelayDraw p = processing_->Draw(s.k, processing_rng_);
    s.processing_s = p.delay_s;
    loop.SendMeasurement(s, t_ns, SecondsToTicks(p.delay_s * loop.sc_scale), p.lost);
    if (camera_) {
      const CartPendulumBodies& bodies = *loop.plant->Bodies();
      std::vector<rig::Pose> poses;
      for (double dt : camera_->SubframeOffsets()) poses.push_back(bodies.ExtrapolatedPose(dt));
      pending_pose_ = bodies.Pose();
      pending_mid_pose_ = MeanPose(poses);
      pending_frame_ = camera_->Capture(poses, s.t_s);
    }
  }
  void OnExposure(LoopState&, std::int64_t) override { assert(false && "ground truth schedules no exposure"); }
  void AfterControl(LoopState& loop, const SampleRecord& s) override {
    if (camera_) loop.EmitFrame(s, pending_frame_, pending_pose_, pending_mid_pose_);
  }
  vision::ExposureTiming CameraTiming() const override {
    return camera_ ? camera_->timing() : vision::ExposureTiming{};
  }

 private:
  std::vector<double> noise_std_;
  std::unique_ptr<network::DelayModel> processing_;
  core::Rng processing_rng_, noise_rng_;
  VelocityEstimator velocity_;
  std::unique_ptr<VisionPipeline> camera_;  // frames for people only
  CapturedFrame pending_frame_;             // rendered at s_k, shown after the update
  rig::Pose pending_pose_, pending_mid_pose_;
};

class Vision : public Sensing {
 public:
  // without frames wanted, the sensor converts only the pixels the estimator reads
  Vision(const LoopConfig& config, int render_threads, bool frames_wanted, const vision::ExternalEstimator& estimator,
         bool y12, bool concurrent)
      : concurrent_(concurrent),
        camera_(config, config.simulation.seed, render_threads, frames_wanted || estimator),
        compute_(MakeComputeTime(config.vision.compute_time, config.simulation.seed)),
        subframes_(camera_.SubframeOffsets()),
        velocity_(config.sensing.velocity, config.sensing.velocity_cutoff_hz) {
    if (estimator) camera_.UseEstimator(estimator);
    if (y12) camera_.KeepY12();
  }

  void OnTrigger(LoopState& loop, SampleRecord& s, Tick t_ns) override {
    exposure_poses_.clear();
    trigger_pose_ = loop.plant->Bodies()->Pose();
    s.detected = false;  // until the frame is taken and gives an estimate
    exposing_ = s.k;
    for (double offset_s : subframes_) loop.queue.Push(t_ns + SecondsToTicks(offset_s), EventType::kExposure, s.k);
  }

  void OnExposure(LoopState& loop, std::int64_t k) override {
    exposure_poses_.push_back(loop.plant->Bodies()->Pose());
    if (exposure_poses_.size() < subframes_.size()) return;
    exposing_.reset();
    // the sensor is about to take the next frame: the one it holds has its estimate now
    if (!waiting_.empty() && !waiting_.back().estimated) Estimate(loop, waiting_.back());
    SampleRecord& s = loop.Record(k);
    Waiting w;
    w.k = k;
    w.trigger_pose = trigger_pose_;
    w.mid_exposure_pose = MeanPose(exposure_poses_);
    ++loop.result.frames;
    w.sent_ns = SecondsToTicks(s.t_s + camera_.camera_latency_s() * loop.sc_scale);
    if (concurrent_) return FormAside(loop, std::move(w), s.t_s);
    // formed once the frame is needed (Finish): the simulation goes on meanwhile, while
    // the second renderer draws the sub-frames it took
    camera_.BeginForm(exposure_poses_, s.t_s);
    if (compute_->ReadsMeasured()) {
      Estimate(loop, w);
      Send(loop, w);
      return;
    }
    w.sender_delay_ns = SenderDelay(loop, s, 0.0);
    const Tick due_ns = w.sent_ns + w.sender_delay_ns;
    waiting_.push_back(std::move(w));
    if (due_ns > loop.plant->now()) {
      loop.queue.Push(due_ns, EventType::kFrameSent, k);
    } else {
      OnFrameSent(loop, k);
    }
  }
  // frame k's packet, and those of the frames before it still waiting (the packets
  // leave in k's order, as the channel draws their delays)
  void OnFrameSent(LoopState& loop, std::int64_t k) override {
    while (!waiting_.empty() && waiting_.front().k <= k) {
      Waiting& w = waiting_.front();
      if (!w.estimated) {
        // the second renderer draws the next exposure's sub-frames known so far once done
        // with this frame's, while this thread forms and estimates it
        if (exposing_ && !concurrent_) camera_.DrawAhead(exposure_poses_);
        Estimate(loop, w);
      }
      Send(loop, w);
      waiting_.pop_front();
    }
  }
  void Flush(LoopState& loop) override {
    if (!waiting_.empty()) OnFrameSent(loop, waiting_.back().k);
  }
  void AfterControl(LoopState&, const SampleRecord&) override {}
  vision::ExposureTiming CameraTiming() const override {
    for (const Waiting& w : waiting_)
      if (w.work.valid()) w.work.wait();
    return camera_.timing();
  }
  std::optional<std::int64_t> Exposing() const override {
    return waiting_.empty() ? exposing_ : std::optional<std::int64_t>(waiting_.front().k);
  }
  ~Vision() override {
    for (Waiting& w : waiting_)
      if (w.work.valid()) w.work.wait();
  }

 private:
  // a formed frame whose packet has not left yet
  struct Waiting {
    std::int64_t k = 0;
    std::future<void> work;  // concurrent: its forming and estimation on the camera's thread
    CapturedFrame frame;
    bool formed = false, estimated = false;
    rig::Pose trigger_pose, mid_exposure_pose;
    Tick sent_ns = 0, sender_delay_ns = 0;
  };
  // concurrent: frame w.k formed and estimated on a thread of its own while the loop goes
  // on; its packet waits for sent_ns (and, where the compute time is measured, leaves
  // once that is known, with it as the sender's delay: the instant is the same)
  void FormAside(LoopState& loop, Waiting w, double t_s) {
    SampleRecord& s = loop.Record(w.k);
    if (!compute_->ReadsMeasured()) w.sender_delay_ns = SenderDelay(loop, s, 0.0);
    const Tick due_ns = w.sent_ns + w.sender_delay_ns;
    waiting_.push_back(std::move(w));
    Waiting& q = waiting_.back();  // a deque's elements stay where they are
    q.work = std::async(std::launch::async, [this, &q, poses = exposure_poses_, t_s] {
      camera_.BeginForm(poses, t_s);
      q.frame = camera_.FinishForm();
      camera_.Estimate(q.frame, t_s);
    });
    loop.queue.Push(std::max(due_ns, loop.plant->now()), EventType::kFrameSent, q.k);
  }
  // frame k's compute time (from the estimator's `measured_s` where the mode reads
  // it) as the sender's delay, recorded on s
  Tick SenderDelay(LoopState& loop, SampleRecord& s, double measured_s) {
    double compute_s = compute_->Seconds(s.k, measured_s);
    s.processing_s = compute_s;
    loop.RecordCompute(s.k, network::TraceEntry{false, SecondsToTicks(compute_s)});
    compute_s *= loop.sc_scale;
    return SecondsToTicks(compute_s);
  }
  // the frame's forming, begun at its exposure's end, completed
  void Finish(Waiting& w) {
    if (w.formed) return;
    w.frame = camera_.FinishForm();
    w.formed = true;
  }
  void Estimate(LoopState& loop, Waiting& w) {
    if (w.work.valid()) {  // concurrent: the camera's thread has done it
      w.work.get();
      w.formed = true;
    } else {
      Finish(w);
      camera_.Estimate(w.frame, loop.Record(w.k).t_s);
    }
    loop.result.measured_compute_s.push_back(w.frame.compute_s);
    w.estimated = true;
  }
  void Send(LoopState& loop, Waiting& w) {
    SampleRecord& s = loop.Record(w.k);
    if (compute_->ReadsMeasured()) w.sender_delay_ns = SenderDelay(loop, s, w.frame.compute_s);
    if (w.frame.state) {
      s.detected = true;
      // the cart-pendulum's state layout of (90): [α, θ, α', θ']
      s.x_measured = Eigen::Vector4d(w.frame.state->alpha_m, w.frame.state->theta_rad, w.frame.state->alpha_dot_mps,
                                     w.frame.state->theta_dot_radps);
      velocity_.Apply(s.t_s, s.x_measured);
      loop.SendMeasurement(s, w.sent_ns, w.sender_delay_ns, false);
    } else {
      ++loop.result.frames_without_detection;
    }
    loop.EmitFrame(s, w.frame, w.trigger_pose, w.mid_exposure_pose);
  }
  bool concurrent_;
  std::deque<Waiting> waiting_;  // in k's order
  std::optional<std::int64_t> exposing_;
  VisionPipeline camera_;
  std::unique_ptr<ComputeTime> compute_;
  std::vector<double> subframes_;
  VelocityEstimator velocity_;
  std::vector<rig::Pose> exposure_poses_;
  rig::Pose trigger_pose_;
};

}  // namespace

rig::Pose MeanPose(const std::vector<rig::Pose>& poses) {
  rig::Pose mean;
  for (const rig::Pose& p : poses) {
    mean.cart_position_m += p.cart_position_m;
    mean.pendulum_angle_rad += p.pendulum_angle_rad;
  }
  if (poses.empty()) return mean;
  mean.cart_position_m /= static_cast<double>(poses.size());
  mean.pendulum_angle_rad /= static_cast<double>(poses.size());
  return mean;
}

// one case per SensingSource and no default: a source without its strategy does not
// compile (-Wswitch)
std::unique_ptr<Sensing> MakeSensing(const LoopConfig& config, bool frames_wanted, int render_threads,
                                     const vision::ExternalEstimator& estimator, bool y12, bool concurrent) {
  switch (config.sensing.source) {
    case SensingSource::kGroundTruth:
      return std::make_unique<GroundTruth>(config, config.sensing, frames_wanted, render_threads, y12);
    case SensingSource::kVision:
      return std::make_unique<Vision>(config, render_threads, frames_wanted, estimator, y12, concurrent);
  }
  throw std::logic_error("sensing: a source without a strategy");
}

}  // namespace twin::engine
