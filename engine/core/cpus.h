// The CPUs this process may run on (its affinity mask, which `taskset` sets), for the
// choices that pay only with a second CPU: a second renderer, its spinning waits, a
// thread for samples.csv's text, a module opened ahead.
#pragma once

#include <sched.h>

namespace twin::core {

inline int UsableCpus() {
  cpu_set_t cpus;
  CPU_ZERO(&cpus);
  return sched_getaffinity(0, sizeof cpus, &cpus) == 0 ? CPU_COUNT(&cpus) : 1;
}

}  // namespace twin::core
