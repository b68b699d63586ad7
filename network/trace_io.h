// CSV traces of per-packet network delays, written from a run and read back by the
// replay model. Format (header required):
//   channel,k,delay_s
//   sensor_to_controller,0,0.004213577
//   sensor_to_controller,1,lost
// Delays are written with 9 decimals (whole nanoseconds), so a replay reproduces
// the recorded deliveries exactly. The `channel` column may be left out of a file
// with a single channel (header `k,delay_s`).
#pragma once

#include <cstdint>
#include <limits>
#include <ostream>
#include <string>
#include <vector>

#include "network/delay_model.h"

namespace twin::network {

// the longest delay a trace may hold, s (a year; a finite number of nanoseconds)
inline constexpr double kMaxTraceDelayS = 3.15e7;

struct NamedTrace {
  std::string channel;
  const Trace* trace;
};

// Rows written as they come (a long trace need not be held in memory); the header
// is written on construction.
class TraceCsvWriter {
 public:
  explicit TraceCsvWriter(std::ostream& out);
  void Row(const std::string& channel, std::int64_t k, const TraceEntry& e);

 private:
  std::ostream& out_;
};

void WriteTraceCsv(std::ostream& out, const std::vector<NamedTrace>& traces);

// Reads the rows of `channel` (all rows when the file has no channel column); rows of
// k beyond `last_k` are checked but not kept (a run holds what it replays, however long
// the file). Throws NetworkError "file:line: what" for malformed rows, negative
// delays, duplicate k, or a file without rows for the channel.
Trace ReadTraceCsv(const std::string& path, const std::string& channel,
                   std::int64_t last_k = std::numeric_limits<std::int64_t>::max());

}  // namespace twin::network
