// The calling thread under SCHED_FIFO (sched(7)) for the life of the object, for `twin serve
// --pace realtime`: the pacing thread then preempts the camera's thread and the peer at once
// when its sleep ends, instead of waiting out their slice under the default scheduler
// (EEVDF's base slice is 0.75 ms scaled up with the CPUs, of the order of the 1 ms overrun
// bound). Threads it starts (the camera's) get the default policy back (SCHED_RESET_ON_FORK),
// so only the pacing thread is raised. Raising needs CAP_SYS_NICE or an RLIMIT_RTPRIO of at
// least the priority; without either the thread stays as it was and why() says so. The
// destructor, on whichever thread it runs, gives the raised thread its policy back.
#pragma once

#include <sys/types.h>

#include <string>

namespace twin::engine {

class RealTimeThread {
 public:
  // priority 1-99; 0 leaves the thread as it is
  explicit RealTimeThread(int priority);
  ~RealTimeThread();
  RealTimeThread(const RealTimeThread&) = delete;
  RealTimeThread& operator=(const RealTimeThread&) = delete;

  bool raised() const { return raised_; }
  int priority() const { return raised_ ? priority_ : 0; }
  // why the thread was not raised ("" when it was or when priority was 0)
  const std::string& why() const { return why_; }

 private:
  int priority_ = 0;
  pid_t tid_ = 0;
  bool raised_ = false;
  int old_policy_ = 0, old_priority_ = 0;
  std::string why_;
};

}  // namespace twin::engine
