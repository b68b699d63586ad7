#include "engine/loop/stepped_loop.h"

#include <cassert>
#include <chrono>

#include "engine/loop/loop_state.h"
#include "engine/loop/sensing.h"

namespace twin::engine {
namespace {

// the action the caller gives, as the law of the stepped loop's controller (which
// gives no predicted state: samples.csv's gain_ columns stay empty)
class HeldLaw : public control::ControllerLaw {
 public:
  explicit HeldLaw(const Eigen::VectorXd& u) : u_(u) {}
  control::LawOutput Compute(std::int64_t, int, const control::Vector&, const control::InputLog&) const override {
    return {u_, control::Vector()};
  }
  control::Vector WithoutMeasurement(std::int64_t, int) const override { return u_; }

 private:
  const Eigen::VectorXd& u_;
};

}  // namespace

struct SteppedLoop::Impl {
  Impl(const LoopConfig& config, RunOptions o) : options(std::move(o)) {
    options.law = [this](const LoopConfig&, const control::Design&) { return std::make_unique<HeldLaw>(action); };
    loop = std::make_unique<LoopState>(config, options);
  }
  RunOptions options;
  Eigen::VectorXd action;
  std::chrono::steady_clock::time_point wall_start = std::chrono::steady_clock::now();
  std::unique_ptr<LoopState> loop;
  bool stopped = false, finished = false;
};

SteppedLoop::SteppedLoop(const LoopConfig& config, RunOptions options)
    : impl_(std::make_unique<Impl>(config, std::move(options))) {
  LoopState& loop = *impl_->loop;
  Start(loop);
}

SteppedLoop::~SteppedLoop() = default;

bool SteppedLoop::Advance() {
  LoopState& loop = *impl_->loop;
  if (impl_->finished || loop.paused) return !impl_->finished;
  const Ran ran = RunEvents(loop, true);
  impl_->stopped = ran == Ran::kStopped;
  return ran == Ran::kPaused;
}

std::int64_t SteppedLoop::k() const { return impl_->loop->paused ? impl_->loop->paused->index : -1; }

double SteppedLoop::t_s() const { return core::TicksToSeconds(impl_->loop->plant->now()); }

const control::Measurement* SteppedLoop::measurement() const {
  const LoopState& loop = *impl_->loop;
  const std::optional<control::Measurement>& usable = loop.newest && loop.newest->k >= k() ? loop.previous : loop.newest;
  return usable ? &*usable : nullptr;
}

Eigen::VectorXd SteppedLoop::true_state() const { return impl_->loop->plant->State(); }

SampleRecord SteppedLoop::Step(const Eigen::VectorXd& u) {
  LoopState& loop = *impl_->loop;
  assert(loop.paused && "Step follows an Advance that paused");
  impl_->action = u;
  const Event e = *loop.paused;
  loop.paused.reset();
  OnControl(loop, e);
  SampleRecord s = loop.Record(e.index);
  loop.Settle(false);
  return s;
}

RunResult SteppedLoop::Finish() {
  LoopState& loop = *impl_->loop;
  impl_->finished = true;
  End(loop, impl_->stopped ? Ran::kStopped : Ran::kEnded);
  loop.result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - impl_->wall_start).count();
  return std::move(loop.result);
}

}  // namespace twin::engine
