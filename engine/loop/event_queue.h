// The one queue that drives the loop: events ordered by time, then by a class
// (a packet's sending before its arrival, arrivals before the sensor, the sensor
// before the controller, so an update at s_k sees everything that arrived by s_k),
// then by insertion order.
#pragma once

#include <cstdint>
#include <queue>
#include <vector>

#include "engine/core/tick.h"

namespace twin::engine {

using core::Tick;

enum class EventType : int {
  kFrameSent = 0,           // frame k's measurement enters the network (before anything it can reach)
  kMeasurementArrival = 1,  // ξ_k: x(s_k) reaches the controller
  kCommandArrival = 2,      // t_k: u_k reaches the actuator
  kImpulse = 3,             // a disturbance impulse
  kExposure = 4,            // a sub-frame instant of the exposure after s_k
  kSample = 5,              // s_k: camera trigger / sensor
  kControl = 6,             // s_k: controller update
  kEnd = 7,
};

struct Event {
  Tick time_ns = 0;
  EventType type = EventType::kEnd;
  std::int64_t index = 0;  // k, or the impulse number
  std::uint64_t seq = 0;
};

class EventQueue {
 public:
  void Push(Tick time_ns, EventType type, std::int64_t index) { heap_.push(Event{time_ns, type, index, next_seq_++}); }
  bool empty() const { return heap_.empty(); }
  Tick next_time_ns() const { return heap_.top().time_ns; }
  Event Pop() {
    Event e = heap_.top();
    heap_.pop();
    return e;
  }

 private:
  struct Later {
    bool operator()(const Event& a, const Event& b) const {
      if (a.time_ns != b.time_ns) return a.time_ns > b.time_ns;
      if (a.type != b.type) return static_cast<int>(a.type) > static_cast<int>(b.type);
      return a.seq > b.seq;
    }
  };
  std::priority_queue<Event, std::vector<Event>, Later> heap_;
  std::uint64_t next_seq_ = 0;
};

}  // namespace twin::engine
