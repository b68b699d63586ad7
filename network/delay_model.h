// Per-packet delay models for one direction of the network. A draw for packet k
// returns its network delay in seconds, or `lost`. Models compose in a Channel as
//   delay = base(k) + jitter(k) [+ congestion delay in the Markov bad state],
//   lost  = Bernoulli(loss_probability) or the Markov state's loss.
// Each model reports its bounds so the engine can check them against (3) and (4)-(6).
#pragma once

#include <limits>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/core/error.h"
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

struct DelayModelConfig {
  enum class Kind { kConstant, kUniform, kPattern, kTruncatedNormal, kLogNormal, kHistogram, kReplay };
  Kind kind = Kind::kConstant;
  double value_s = 0.0;                                      // constant
  double min_s = 0.0;                                        // uniform; lower truncation
  double max_s = std::numeric_limits<double>::infinity();    // uniform; upper truncation
  double mean_s = 0.0;                                       // normal: of the untruncated law; lognormal: of the delay
  double std_s = 0.0;                                        // likewise
  std::vector<double> values_s;                              // pattern, repeated by k (as (85))
  std::vector<double> edges_s;                               // histogram bin edges (ascending)
  std::vector<double> weights;                               // histogram bin weights (≥ 0, one per bin)
  std::shared_ptr<const Trace> trace;                        // replay
  std::string trace_file, trace_channel;                     // replay: where it came from
};

class DelayModel {
 public:
  virtual ~DelayModel() = default;
  virtual DelayDraw Draw(std::int64_t k, Rng& rng) = 0;
  virtual DelayBounds Bounds() const = 0;
};

// Throws NetworkError for invalid parameters (negative delay, max < min, weights
// that do not sum to a positive value, ...).
std::unique_ptr<DelayModel> MakeDelayModel(const DelayModelConfig& config);

// Closed-form moments of the models, for tests and reports.
double TruncatedNormalMean(double mu, double sigma, double a, double b);
double TruncatedNormalVariance(double mu, double sigma, double a, double b);

}  // namespace twin::network
