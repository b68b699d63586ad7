#include "network/wire.h"

#include <cmath>
#include <cstring>

namespace twin::network::wire {
namespace {

constexpr std::uint8_t kMagic[4] = {'T', 'W', 'I', 'N'};

// little-endian writing and reading, whatever the host's byte order
class Writer {
 public:
  Writer(MessageType type, std::uint64_t session) {
    out_.reserve(kMaxDatagramBytes);
    out_.insert(out_.end(), kMagic, kMagic + 4);
    U16(kVersion);
    U16(static_cast<std::uint16_t>(type));
    U64(session);
  }
  void U16(std::uint16_t v) { Bytes(v, 2); }
  void U32(std::uint32_t v) { Bytes(v, 4); }
  void I32(std::int32_t v) { Bytes(static_cast<std::uint32_t>(v), 4); }
  void U64(std::uint64_t v) { Bytes(v, 8); }
  void I64(std::int64_t v) { Bytes(static_cast<std::uint64_t>(v), 8); }
  void F64(double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, 8);
    U64(bits);
  }
  void F64s(const std::vector<double>& v) {
    for (double x : v) F64(x);
  }
  Datagram Done() { return std::move(out_); }

 private:
  void Bytes(std::uint64_t v, int count) {
    for (int i = 0; i < count; ++i) out_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  Datagram out_;
};

class Reader {
 public:
  explicit Reader(const std::uint8_t* p) : p_(p) {}
  std::uint64_t Bytes(int count) {
    std::uint64_t v = 0;
    for (int i = 0; i < count; ++i) v |= static_cast<std::uint64_t>(p_[i]) << (8 * i);
    p_ += count;
    return v;
  }
  std::uint16_t U16() { return static_cast<std::uint16_t>(Bytes(2)); }
  std::uint32_t U32() { return static_cast<std::uint32_t>(Bytes(4)); }
  std::int32_t I32() { return static_cast<std::int32_t>(U32()); }
  std::uint64_t U64() { return Bytes(8); }
  std::int64_t I64() { return static_cast<std::int64_t>(U64()); }
  double F64() {
    const std::uint64_t bits = U64();
    double v;
    std::memcpy(&v, &bits, 8);
    return v;
  }
  // count doubles into v (whose storage is reused); false if one is not finite
  bool F64s(std::size_t count, std::vector<double>& v) {
    v.resize(count);
    bool finite = true;
    for (double& x : v) finite &= std::isfinite(x = F64());
    return finite;
  }

 private:
  const std::uint8_t* p_;
};

Reject DecodeWelcome(Reader& r, std::size_t size, Welcome& w) {
  if (size != 56) return Reject::kSize;
  w.n = r.U32();
  w.m = r.U32();
  w.period_ns = r.I64();
  w.N1 = r.I32();
  w.N2 = r.I32();
  const std::uint32_t pace = r.U32();
  r.U32();
  w.duration_ns = r.I64();
  if (w.n == 0 || w.m == 0 || w.n > kMaxDimension || w.m > kMaxDimension) return Reject::kDimension;
  if (pace > 1) return Reject::kType;
  w.pace = static_cast<Pace>(pace);
  return Reject::kNone;
}

Reject DecodeMeasurement(Reader& r, std::size_t size, const Expect& e, MeasurementMsg& msg) {
  if (size != 48 + 8 * std::size_t{e.n}) return Reject::kSize;
  msg.k = r.I64();
  msg.s_ns = r.I64();
  msg.sent_ns = r.I64();
  msg.detected = (r.U32() & 1u) != 0;
  if (r.U32() != e.n) return Reject::kDimension;
  return r.F64s(e.n, msg.x) ? Reject::kNone : Reject::kNotFinite;
}

Reject DecodeCommand(Reader& r, std::size_t size, const Expect& e, Command& c) {
  if (size < 40) return Reject::kSize;
  c.k = r.I64();
  c.peer_sent_ns = r.I64();
  const bool with_x = (r.U32() & 1u) != 0;
  if (size != 40 + 8 * (std::size_t{e.m} + (with_x ? e.n : 0))) return Reject::kSize;
  if (r.U32() != e.m) return Reject::kDimension;
  bool finite = r.F64s(e.m, c.u);
  if (with_x) {
    finite &= r.F64s(e.n, c.x_gain);
  } else {
    c.x_gain.clear();
  }
  return finite ? Reject::kNone : Reject::kNotFinite;
}

}  // namespace

const char* ToString(Reject r) {
  switch (r) {
    case Reject::kNone: return "none";
    case Reject::kSize: return "size";
    case Reject::kMagic: return "magic";
    case Reject::kVersion: return "version";
    case Reject::kType: return "type";
    case Reject::kSession: return "session";
    case Reject::kDimension: return "dimension";
    case Reject::kNotFinite: return "not_finite";
    case Reject::kCount: break;
  }
  return "?";
}

Datagram EncodeHello() { return Writer(MessageType::kHello, 0).Done(); }

Datagram EncodeWelcome(std::uint64_t session, const Welcome& w) {
  Writer out(MessageType::kWelcome, session);
  out.U32(w.n);
  out.U32(w.m);
  out.I64(w.period_ns);
  out.I32(w.N1);
  out.I32(w.N2);
  out.U32(static_cast<std::uint32_t>(w.pace));
  out.U32(0);
  out.I64(w.duration_ns);
  return out.Done();
}

Datagram EncodeMeasurement(std::uint64_t session, const MeasurementMsg& msg) {
  Writer out(MessageType::kMeasurement, session);
  out.I64(msg.k);
  out.I64(msg.s_ns);
  out.I64(msg.sent_ns);
  out.U32(msg.detected ? 1u : 0u);
  out.U32(static_cast<std::uint32_t>(msg.x.size()));
  out.F64s(msg.x);
  return out.Done();
}

Datagram EncodeTick(std::uint64_t session, const Tick& t) {
  Writer out(MessageType::kTick, session);
  out.I64(t.k);
  out.I64(t.s_ns);
  return out.Done();
}

Datagram EncodeCommand(std::uint64_t session, const Command& c) {
  Writer out(MessageType::kCommand, session);
  out.I64(c.k);
  out.I64(c.peer_sent_ns);
  out.U32(c.x_gain.empty() ? 0u : 1u);
  out.U32(static_cast<std::uint32_t>(c.u.size()));
  out.F64s(c.u);
  out.F64s(c.x_gain);
  return out.Done();
}

Datagram EncodeBye(std::uint64_t session, const Bye& b) {
  Writer out(MessageType::kBye, session);
  out.U32(b.status);
  out.U32(0);
  out.I64(b.last_k);
  return out.Done();
}

Reject Decode(const std::uint8_t* data, std::size_t size, const Expect& expect, Message& out) {
  if (size < kHeaderBytes || size > kMaxDatagramBytes) return Reject::kSize;
  if (std::memcmp(data, kMagic, 4) != 0) return Reject::kMagic;
  Reader r(data + 4);
  if (r.U16() != kVersion) return Reject::kVersion;
  const std::uint16_t type = r.U16();
  out.session = r.U64();
  if (type < 1 || type > 6) return Reject::kType;
  out.type = static_cast<MessageType>(type);
  if (out.type == MessageType::kHello) return size == kHeaderBytes ? Reject::kNone : Reject::kSize;
  // a welcome brings the session id; everything else must carry it
  if (out.type != MessageType::kWelcome && out.session != expect.session) return Reject::kSession;
  switch (out.type) {
    case MessageType::kWelcome: return DecodeWelcome(r, size, out.welcome);
    case MessageType::kMeasurement: return DecodeMeasurement(r, size, expect, out.measurement);
    case MessageType::kTick:
      if (size != 32) return Reject::kSize;
      out.tick.k = r.I64();
      out.tick.s_ns = r.I64();
      return Reject::kNone;
    case MessageType::kCommand: return DecodeCommand(r, size, expect, out.command);
    case MessageType::kBye:
      if (size != 32) return Reject::kSize;
      out.bye.status = r.U32();
      r.U32();
      out.bye.last_k = r.I64();
      return Reject::kNone;
    case MessageType::kHello: break;
  }
  return Reject::kType;
}

}  // namespace twin::network::wire
