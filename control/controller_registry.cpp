// The registered controllers: one X(NAME) line each, NAME() defined in
// controllers/NAME's file. The order is the order of listings and reports.
#include <algorithm>

#include "control/controller.h"

#define TWIN_CONTROLLERS(X) \
  X(Predictor)              \
  X(Lqr)                    \
  X(NonPredictive)          \
  X(LqrPredicted)

namespace twin::control {

#define TWIN_DECLARE(NAME) ControllerInfo NAME##Controller();
TWIN_CONTROLLERS(TWIN_DECLARE)
#undef TWIN_DECLARE

const std::vector<ControllerInfo>& Controllers() {
#define TWIN_ENTRY(NAME) NAME##Controller(),
  static const std::vector<ControllerInfo> all{TWIN_CONTROLLERS(TWIN_ENTRY)};
#undef TWIN_ENTRY
  return all;
}

const ControllerInfo* FindController(std::string_view name) {
  const auto& all = Controllers();
  const auto it = std::find_if(all.begin(), all.end(), [&](const ControllerInfo& c) { return name == c.name; });
  return it == all.end() ? nullptr : &*it;
}

const ControllerInfo* BaselineController() {
  const auto& all = Controllers();
  const auto it = std::find_if(all.begin(), all.end(), [](const ControllerInfo& c) { return c.is_baseline; });
  return it == all.end() ? nullptr : &*it;
}

std::string ControllerNames() {
  std::string out;
  for (const ControllerInfo& c : Controllers()) out += (out.empty() ? "" : ", ") + std::string(c.name);
  return out;
}

SampledController MakeController(std::string_view name, const Design& design, int N1) {
  const ControllerInfo* info = FindController(name);
  if (!info) throw DesignError("unknown controller '" + std::string(name) + "'; known: " + ControllerNames());
  if (info->needs_baseline && design.K_lqr.size() == 0) {
    throw DesignError("the " + std::string(name) + " controller needs the LQR gain of a 'baseline' section",
                      DesignError::Part::kBaseline);
  }
  return MakeController(info->make(design), design, N1);
}

SampledController MakeController(std::unique_ptr<ControllerLaw> law, const Design& design, int N1) {
  return SampledController(std::move(law), static_cast<int>(design.ext.m), N1, Lookback(design.ext));
}

}  // namespace twin::control
