// The twin's UDP protocol (`twin serve`, `twin control`; docs/udp.md): version 1, every
// field little-endian, doubles IEEE 754 binary64, one message per datagram. Every
// datagram starts with the same 16-byte header:
//
//   offset  size  field
//   0       4     magic "TWIN" (bytes 54 57 49 4E)
//   4       2     version (1)
//   6       2     type (MessageType)
//   8       8     session id (0 in a hello; the twin's random id in everything after)
//
// and then, by type (sizes are exact; anything else is dropped):
//
//   hello    peer → twin   (nothing)                                         16 bytes
//   welcome  twin → peer   u32 n, u32 m, i64 Δ ns, i32 N1, i32 N2,
//                          u32 pace (0 lockstep, 1 real time), u32 0,
//                          i64 duration ns                                   56 bytes
//   measure  twin → peer   i64 k, i64 s_k ns, i64 sent ns, u32 flags
//                          (bit 0: detected), u32 n, n × f64 x(s_k)           48 + 8n
//   tick     twin → peer   i64 k, i64 s_k ns                                 32 bytes
//   command  peer → twin   i64 k, i64 peer's send time ns (its own clock),
//                          u32 flags (bit 0: the state the gain acted on follows),
//                          u32 m, m × f64 u_k [, n × f64 x_gain]             40 + 8m [+ 8n]
//   bye      either way    u32 status (the twin's RunStatus, 0 from a peer),
//                          u32 0, i64 the last k                             32 bytes
//
// Times are nanoseconds of the run's own clock (simulated time in lockstep, time since
// the run's start in real time). A decoded message is checked against what the
// receiver knows (Expect): a datagram of another size, version, session or type, with
// a value that is not finite, or with dimensions other than the scene's is rejected
// with its reason, which the receiver counts. Decoding allocates nothing beyond the
// message's vectors, whose sizes are bounded by the scene's n and m.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace twin::network::wire {

inline constexpr std::uint16_t kVersion = 1;
inline constexpr std::size_t kHeaderBytes = 16;
// the largest datagram either side sends or reads (n, m ≤ kMaxDimension)
inline constexpr std::size_t kMaxDimension = 64;
inline constexpr std::size_t kMaxDatagramBytes = 48 + 16 * kMaxDimension;

enum class MessageType : std::uint16_t { kHello = 1, kWelcome = 2, kMeasurement = 3, kTick = 4, kCommand = 5, kBye = 6 };
enum class Pace : std::uint32_t { kLockstep = 0, kRealtime = 1 };

struct Welcome {
  std::uint32_t n = 0, m = 0;
  std::int64_t period_ns = 0;
  std::int32_t N1 = 0, N2 = 0;
  Pace pace = Pace::kLockstep;
  std::int64_t duration_ns = 0;
};
struct MeasurementMsg {
  std::int64_t k = 0, s_ns = 0, sent_ns = 0;
  bool detected = true;
  std::vector<double> x;
};
struct Tick {
  std::int64_t k = 0, s_ns = 0;
};
struct Command {
  std::int64_t k = 0, peer_sent_ns = 0;
  std::vector<double> u;
  std::vector<double> x_gain;  // empty when the peer gives none
};
struct Bye {
  std::uint32_t status = 0;
  std::int64_t last_k = -1;
};

// why a datagram was not taken, for the receiver's counters
enum class Reject : int {
  kNone = 0,
  kSize,        // shorter than a header, or not its type's exact size
  kMagic,       // not "TWIN"
  kVersion,     // another version
  kType,        // unknown, or not one this receiver takes
  kSession,     // another session id
  kDimension,   // n or m not the scene's
  kNotFinite,   // a NaN or an infinity
  kCount
};
const char* ToString(Reject r);

// What a receiver knows: the session (0 before the welcome) and the scene's sizes.
struct Expect {
  std::uint64_t session = 0;
  std::uint32_t n = 0, m = 0;
};

using Datagram = std::vector<std::uint8_t>;

Datagram EncodeHello();
Datagram EncodeWelcome(std::uint64_t session, const Welcome& w);
Datagram EncodeMeasurement(std::uint64_t session, const MeasurementMsg& msg);
Datagram EncodeTick(std::uint64_t session, const Tick& t);
Datagram EncodeCommand(std::uint64_t session, const Command& c);
Datagram EncodeBye(std::uint64_t session, const Bye& b);

// One decoded datagram: its type and the message of that type (the others untouched).
// The vectors are reused from one Decode to the next.
struct Message {
  MessageType type = MessageType::kHello;
  std::uint64_t session = 0;
  Welcome welcome;
  MeasurementMsg measurement;
  Tick tick;
  Command command;
  Bye bye;
};

// kNone and `out` filled, or the reason the datagram is dropped. A welcome is checked
// for its own sizes only (≤ kMaxDimension): the peer learns n and m from it.
Reject Decode(const std::uint8_t* data, std::size_t size, const Expect& expect, Message& out);

}  // namespace twin::network::wire
