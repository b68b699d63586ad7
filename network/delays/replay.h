// replay {file[, channel]}: the delays (and losses) of a recorded trace (trace_io.h),
// packet by packet; a packet the trace does not cover is an error. Relative paths from
// the scene's folder; `channel` defaults to the link the delay belongs to (NameReplay,
// when validated). The file is read (Read) once the scene knows its run's last packet,
// and only the rows up to it are kept.
#pragma once

#include <algorithm>
#include <limits>
#include <memory>
#include <string>

#include "network/delay_model.h"
#include "network/trace_io.h"

namespace twin::network {

struct ReplayDelay {
  static constexpr const char* kTag = "model";
  static constexpr const char* kName = "replay";
  std::string file;     // absolute once read from a scene
  std::string channel;  // the trace's channel; empty: the owner's name
  std::shared_ptr<const Trace> trace;

  template <class V>
  void Fields(V& v) {
    v.Path("file", file, "a trace CSV (channel,k,delay_s), relative to the scene's folder");
    v.Field("channel", channel, "the trace's channel to replay (default: the link's own name)");
  }
  // reads the trace's rows up to packet `last_k`
  std::optional<core::Problem> Read(std::int64_t last_k) {
    try {
      trace = std::make_shared<Trace>(ReadTraceCsv(file, channel, last_k));
    } catch (const NetworkError& e) {
      return core::Problem{"file", e.what()};
    }
    return ProblemMakingModel(*this);
  }

  class Model : public DelayModel {
   public:
    explicit Model(std::shared_ptr<const Trace> trace) : trace_(std::move(trace)) {
      if (!trace_ || trace_->empty()) throw NetworkError("the replay trace has no rows");
    }
    DelayDraw Draw(std::int64_t k, Rng&) override {
      const auto it = trace_->find(k);
      if (it == trace_->end()) {
        throw NetworkError("the replay trace has no row for packet k = " + std::to_string(k) +
                           " (it covers k = " + std::to_string(trace_->begin()->first) + ".." +
                           std::to_string(trace_->rbegin()->first) + ")");
      }
      return {it->second.lost, static_cast<double>(it->second.delay_ns) * 1e-9};
    }
    DelayBounds Bounds() const override {
      DelayBounds b{std::numeric_limits<double>::infinity(), 0.0, false};
      for (const auto& [k, e] : *trace_) {
        if (e.lost) {
          b.may_lose = true;
          continue;
        }
        b.min_s = std::min(b.min_s, e.delay_ns * 1e-9);
        b.max_s = std::max(b.max_s, e.delay_ns * 1e-9);
      }
      if (b.min_s > b.max_s) b.min_s = b.max_s = 0.0;
      return b;
    }

   private:
    std::shared_ptr<const Trace> trace_;
  };
  std::unique_ptr<DelayModel> Make() const { return std::make_unique<Model>(trace); }
};

}  // namespace twin::network
