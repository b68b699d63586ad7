// The closed loop's handlers at wall-clock pace with the controller outside
// (closed_loop.h: Pacer): the update that only tells the controller, and its commands
// as they come.
#include <algorithm>

#include "engine/loop/loop_state.h"
#include "engine/loop/sensing.h"

namespace twin::engine {

// paced: the update's bookkeeping, and the controller told; u_k comes when it comes. A
// command later than (5) allows by a period (s_{k+N2+1}) is given up: u_k stays empty.
void OnPacedControl(LoopState& loop, const Event& e, const std::optional<control::Measurement>& usable) {
  const control::ControlUpdate upd = loop.controller.Update(e.index, usable ? &*usable : nullptr);
  SampleRecord& s = loop.Record(e.index);
  s.d = upd.d;
  s.beyond_N1 = upd.beyond_N1;
  if (upd.used) {
    s.used_k = upd.used->k;
    s.x_used = upd.used->x;
  }
  loop.options.pacer->OnUpdate(e.index, e.time_ns);
  const std::int64_t given_up = e.index - loop.config.design.sampling.N2 - 1;
  if (given_up >= loop.first_open_k) {
    SampleRecord& late = loop.Record(given_up);
    if (late.u.size() == 0) late.ca_lost = true;
  }
}

// paced: u_k has come from the controller at c.at_ns and enters the controller→actuator
// channel then; false when its sample has its command already or was given up
bool OnCommandReceived(LoopState& loop, const Pacer::Command& c) {
  if (c.k < loop.first_open_k || c.k >= loop.first_open_k + static_cast<std::int64_t>(loop.open.size())) return false;
  SampleRecord& s = loop.Record(c.k);
  if (s.u.size() != 0 || s.ca_lost || c.u.size() != loop.config.design.plant.B.cols()) return false;
  s.u = c.u;
  s.x_gain = c.x_gain;
  loop.SendCommand(s, c.k * loop.period_ns, c.at_ns, 0);
  if (c.k == loop.open.back().k) loop.sensing->AfterControl(loop, s);
  return true;
}

}  // namespace twin::engine
