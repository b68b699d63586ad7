#include "engine/loop/compute_time.h"

#include <algorithm>
#include <string>

#include "engine/core/random.h"

namespace twin::engine {
namespace {

class Measured : public ComputeTime {
 public:
  explicit Measured(const MeasuredCompute& c) : scale_(c.scale), offset_s_(c.offset_s) {}
  double Seconds(std::int64_t, double measured_s) override { return offset_s_ + measured_s * scale_; }
  bool ReadsMeasured() const override { return true; }
  double Bound_s() const override { return offset_s_; }

 private:
  double scale_, offset_s_;
};

class Model : public ComputeTime {
 public:
  Model(const ModelCompute& c, std::uint64_t seed)
      : model_(network::MakeDelayModel(c.delay)), rng_(seed, "vision/compute") {}
  double Seconds(std::int64_t k, double) override { return model_->Draw(k, rng_).delay_s; }
  double Bound_s() const override { return model_->Bounds().max_s; }

 private:
  std::unique_ptr<network::DelayModel> model_;
  core::Rng rng_;
};

class Replay : public ComputeTime {
 public:
  explicit Replay(const ReplayCompute& c) : trace_(c.trace) {}
  double Seconds(std::int64_t k, double) override {
    const auto it = trace_->find(k);
    if (it == trace_->end()) {
      throw network::NetworkError("the replayed compute-time trace has no row for frame k = " + std::to_string(k));
    }
    return core::TicksToSeconds(it->second.delay_ns);
  }
  double Bound_s() const override {
    core::Tick max_ns = 0;
    for (const auto& [k, e] : *trace_) max_ns = std::max(max_ns, e.delay_ns);
    return core::TicksToSeconds(max_ns);
  }

 private:
  std::shared_ptr<const network::Trace> trace_;
};

}  // namespace

std::unique_ptr<ComputeTime> MeasuredCompute::Make(std::uint64_t) const { return std::make_unique<Measured>(*this); }
std::unique_ptr<ComputeTime> ModelCompute::Make(std::uint64_t seed) const {
  return std::make_unique<Model>(*this, seed);
}
std::unique_ptr<ComputeTime> ReplayCompute::Make(std::uint64_t) const { return std::make_unique<Replay>(*this); }

std::unique_ptr<ComputeTime> MakeComputeTime(const ComputeTimeConfig& c, std::uint64_t seed) {
  return std::visit([&](const auto& mode) { return mode.Make(seed); }, c);
}

}  // namespace twin::engine
