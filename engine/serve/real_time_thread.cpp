#include "engine/serve/real_time_thread.h"

#include <sched.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace twin::engine {

RealTimeThread::RealTimeThread(int priority) : priority_(priority) {
  if (priority <= 0) return;
  tid_ = gettid();
  old_policy_ = sched_getscheduler(0);
  sched_param old{};
  sched_getparam(0, &old);
  old_priority_ = old.sched_priority;
  const sched_param p{priority};
  // on Linux, sched_setscheduler(0, …) applies to the calling thread alone
  if (sched_setscheduler(0, SCHED_FIFO | SCHED_RESET_ON_FORK, &p) == 0) {
    raised_ = true;
  } else {
    why_ = std::string("SCHED_FIFO at priority ") + std::to_string(priority) + " refused: " + std::strerror(errno) +
           (errno == EPERM ? " (it needs CAP_SYS_NICE or an rtprio limit, see ulimit -r)" : "");
  }
}

RealTimeThread::~RealTimeThread() {
  if (!raised_) return;
  const sched_param p{old_priority_};
  sched_setscheduler(tid_, old_policy_, &p);  // ESRCH when the thread has ended: nothing to restore
}

}  // namespace twin::engine
