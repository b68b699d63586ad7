#include "network/delay_model.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

namespace twin::network {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string Num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void RequireNonNegative(double v, const char* name) {
  if (!(v >= 0.0)) throw NetworkError(std::string(name) + " must be ≥ 0 s (got " + Num(v) + ")");
}

class Constant : public DelayModel {
 public:
  explicit Constant(double v) : v_(v) { RequireNonNegative(v, "value_s"); }
  DelayDraw Draw(std::int64_t, Rng&) override { return {false, v_}; }
  DelayBounds Bounds() const override { return {v_, v_, false}; }

 private:
  double v_;
};

class Uniform : public DelayModel {
 public:
  Uniform(double a, double b) : a_(a), b_(b) {
    RequireNonNegative(a, "min_s");
    if (!(b >= a) || !std::isfinite(b)) throw NetworkError("uniform delay needs max_s ≥ min_s (got [" + Num(a) + ", " + Num(b) + "])");
  }
  DelayDraw Draw(std::int64_t, Rng& rng) override { return {false, rng.Uniform(a_, b_)}; }
  DelayBounds Bounds() const override { return {a_, b_, false}; }

 private:
  double a_, b_;
};

class Pattern : public DelayModel {
 public:
  explicit Pattern(std::vector<double> v) : v_(std::move(v)) {
    if (v_.empty()) throw NetworkError("a pattern needs at least one value in values_s");
    for (double x : v_) RequireNonNegative(x, "values_s");
  }
  DelayDraw Draw(std::int64_t k, Rng&) override {
    const auto n = static_cast<std::int64_t>(v_.size());
    return {false, v_[static_cast<size_t>(((k % n) + n) % n)]};
  }
  DelayBounds Bounds() const override { return {*std::min_element(v_.begin(), v_.end()), *std::max_element(v_.begin(), v_.end()), false}; }

 private:
  std::vector<double> v_;
};

// a law drawn by rejection inside [lo, hi]
class Truncated : public DelayModel {
 public:
  Truncated(double lo, double hi) : lo_(lo), hi_(hi) {
    RequireNonNegative(lo, "min_s");
    if (!(hi > lo)) throw NetworkError("max_s must be > min_s (got [" + Num(lo) + ", " + Num(hi) + "])");
  }
  DelayDraw Draw(std::int64_t, Rng& rng) override {
    for (int i = 0; i < 100000; ++i) {
      const double x = Raw(rng);
      if (x >= lo_ && x <= hi_) return {false, x};
    }
    throw NetworkError("the truncation interval [" + Num(lo_) + ", " + Num(hi_) + "] s holds almost none of the distribution");
  }
  DelayBounds Bounds() const override { return {lo_, hi_, false}; }

 protected:
  virtual double Raw(Rng& rng) = 0;

 private:
  double lo_, hi_;
};

class TruncatedNormal : public Truncated {
 public:
  TruncatedNormal(double mu, double sigma, double lo, double hi) : Truncated(lo, hi), mu_(mu), sigma_(sigma) {
    if (!(sigma > 0.0)) throw NetworkError("std_s must be > 0 (got " + Num(sigma) + ")");
  }

 private:
  double Raw(Rng& rng) override { return rng.Normal(mu_, sigma_); }
  double mu_, sigma_;
};

class LogNormal : public Truncated {
 public:
  LogNormal(double mean, double stddev, double lo, double hi) : Truncated(lo, hi) {
    if (!(mean > 0.0) || !(stddev > 0.0)) throw NetworkError("a lognormal delay needs mean_s > 0 and std_s > 0");
    s2_ = std::log(1.0 + (stddev * stddev) / (mean * mean));
    mu_ = std::log(mean) - s2_ / 2.0;
  }

 private:
  double Raw(Rng& rng) override { return std::exp(mu_ + std::sqrt(s2_) * rng.Normal()); }
  double mu_ = 0, s2_ = 0;
};

class Histogram : public DelayModel {
 public:
  Histogram(std::vector<double> edges, std::vector<double> weights) : edges_(std::move(edges)) {
    if (edges_.size() < 2 || weights.size() != edges_.size() - 1) {
      throw NetworkError("a histogram needs n+1 ascending edges_s and n weights");
    }
    RequireNonNegative(edges_.front(), "edges_s");
    for (size_t i = 1; i < edges_.size(); ++i)
      if (!(edges_[i] > edges_[i - 1])) throw NetworkError("histogram edges_s must be strictly ascending");
    double total = 0;
    for (double w : weights) {
      if (!(w >= 0.0)) throw NetworkError("histogram weights must be ≥ 0");
      total += w;
      cumulative_.push_back(total);
    }
    if (!(total > 0.0)) throw NetworkError("histogram weights must not all be zero");
    for (double& c : cumulative_) c /= total;
  }
  DelayDraw Draw(std::int64_t, Rng& rng) override {
    const double u = rng.Uniform();
    const size_t bin = std::min<size_t>(std::upper_bound(cumulative_.begin(), cumulative_.end(), u) - cumulative_.begin(),
                                        cumulative_.size() - 1);
    return {false, rng.Uniform(edges_[bin], edges_[bin + 1])};
  }
  DelayBounds Bounds() const override { return {edges_.front(), edges_.back(), false}; }

 private:
  std::vector<double> edges_, cumulative_;
};

class Replay : public DelayModel {
 public:
  explicit Replay(std::shared_ptr<const Trace> trace) : trace_(std::move(trace)) {
    if (!trace_ || trace_->empty()) throw NetworkError("the replay trace has no rows");
  }
  DelayDraw Draw(std::int64_t k, Rng&) override {
    const auto it = trace_->find(k);
    if (it == trace_->end()) {
      throw NetworkError("the replay trace has no row for packet k = " + std::to_string(k) + " (it covers k = " +
                         std::to_string(trace_->begin()->first) + ".." + std::to_string(trace_->rbegin()->first) + ")");
    }
    return {it->second.lost, static_cast<double>(it->second.delay_ns) * 1e-9};
  }
  DelayBounds Bounds() const override {
    DelayBounds b{kInf, 0.0, false};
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

double Phi(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }
double phi(double x) { return std::exp(-0.5 * x * x) * 0.39894228040143267794; }  // 1/√(2π)

}  // namespace

std::unique_ptr<DelayModel> MakeDelayModel(const DelayModelConfig& c) {
  using K = DelayModelConfig::Kind;
  switch (c.kind) {
    case K::kConstant: return std::make_unique<Constant>(c.value_s);
    case K::kUniform: return std::make_unique<Uniform>(c.min_s, c.max_s);
    case K::kPattern: return std::make_unique<Pattern>(c.values_s);
    case K::kTruncatedNormal: return std::make_unique<TruncatedNormal>(c.mean_s, c.std_s, c.min_s, c.max_s);
    case K::kLogNormal: return std::make_unique<LogNormal>(c.mean_s, c.std_s, c.min_s, c.max_s);
    case K::kHistogram: return std::make_unique<Histogram>(c.edges_s, c.weights);
    case K::kReplay: return std::make_unique<Replay>(c.trace);
  }
  throw NetworkError("unknown delay model");
}

double TruncatedNormalMean(double mu, double sigma, double a, double b) {
  const double al = (a - mu) / sigma, be = (b - mu) / sigma;
  const double Z = Phi(be) - Phi(al);
  return mu + sigma * (phi(al) - (std::isfinite(be) ? phi(be) : 0.0)) / Z;
}

double TruncatedNormalVariance(double mu, double sigma, double a, double b) {
  const double al = (a - mu) / sigma, be = (b - mu) / sigma;
  const double Z = Phi(be) - Phi(al);
  const double pa = phi(al), pb = std::isfinite(be) ? phi(be) : 0.0;
  const double bpb = std::isfinite(be) ? be * pb : 0.0;
  const double t = (pa - pb) / Z;
  return sigma * sigma * (1.0 + (al * pa - bpb) / Z - t * t);
}

}  // namespace twin::network
