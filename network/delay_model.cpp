#include "network/delay_model.h"

#include <cmath>
#include <sstream>

namespace twin::network {
namespace {

double Phi(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }
double phi(double x) { return std::exp(-0.5 * x * x) * 0.39894228040143267794; }  // 1/√(2π)

}  // namespace

std::string FormatNumber(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void RequireNonNegative(double v, const char* name) {
  if (!(v >= 0.0)) throw NetworkError(std::string(name) + " must be ≥ 0 s (got " + FormatNumber(v) + ")");
}

double TruncatedNormalMass(double mu, double sigma, double a, double b) {
  // the tail on the far side of the mean, so that 1 - Φ does not lose the small mass
  const double al = (a - mu) / sigma, be = (b - mu) / sigma;
  if (al > 0) return Phi(-al) - Phi(-be);
  return Phi(be) - Phi(al);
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
