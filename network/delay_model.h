// Per-packet delay models for one direction of the network: the interface and what
// the models share. A draw for packet k returns its network delay in seconds, or
// `lost`. Models compose in a Channel as
//   delay = base(k) + jitter(k) [+ congestion delay in the Markov bad state],
//   lost  = Bernoulli(loss_probability) or the Markov state's loss.
// Each model reports its bounds so the engine can check them against (3) and (4)-(6).
// The models themselves are in delays/, registered in delay_models.h.
#pragma once

#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/core/error.h"
#include "engine/core/fields.h"
#include "engine/core/random.h"
#include "engine/core/tick.h"

namespace twin::network {

using core::Rng;
using core::SecondsToTicks;
using core::Tick;
using core::TicksToSeconds;

// A user's mistake in network parameters or a trace file; the message names what.
class NetworkError : public core::UserError {
 public:
  explicit NetworkError(const std::string& what) : core::UserError(what) {}
};

struct DelayBounds {
  double min_s = 0.0;
  double max_s = 0.0;  // +inf when unbounded
  bool may_lose = false;
};

struct DelayDraw {
  bool lost = false;
  double delay_s = 0.0;
};

// One row of a realized or replayed trace: packet k and its network delay.
struct TraceEntry {
  bool lost = false;
  std::int64_t delay_ns = 0;
};
using Trace = std::map<std::int64_t, TraceEntry>;  // by k

class DelayModel {
 public:
  virtual ~DelayModel() = default;
  virtual DelayDraw Draw(std::int64_t k, Rng& rng) = 0;
  virtual DelayBounds Bounds() const = 0;
};

// "0.007" for messages
std::string FormatNumber(double v);
// Throws NetworkError naming `name` unless v ≥ 0.
void RequireNonNegative(double v, const char* name);
// A draw of `raw` inside [lo, hi] by rejection; throws NetworkError when the
// interval holds almost none of the law.
template <class Raw>
double DrawTruncated(Raw&& raw, double lo, double hi) {
  for (int i = 0; i < 100000; ++i) {
    const double x = raw();
    if (x >= lo && x <= hi) return x;
  }
  throw NetworkError("the truncation interval [" + FormatNumber(lo) + ", " + FormatNumber(hi) +
                     "] s holds almost none of the distribution");
}

// A model's config is valid when its model can be made: for Validate() in delays/.
template <class Config>
std::optional<core::Problem> ProblemMakingModel(const Config& c) {
  try {
    c.Make();
  } catch (const NetworkError& e) {
    return core::Problem{"", e.what()};
  }
  return std::nullopt;
}

// Closed-form moments of the models, for tests and reports.
double TruncatedNormalMean(double mu, double sigma, double a, double b);
// P(a ≤ X ≤ b) for X ~ N(μ, σ²)
double TruncatedNormalMass(double mu, double sigma, double a, double b);
double TruncatedNormalVariance(double mu, double sigma, double a, double b);

}  // namespace twin::network
