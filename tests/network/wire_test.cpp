// The UDP protocol's format (network/wire.h): every message survives its encoding bit
// for bit, has the size the header documents, and every malformed datagram is
// refused with its reason.
#include "network/wire.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace twin::network::wire {
namespace {

const Expect kScene{0x1234'5678'9abc'def0ULL, 4, 1};

Message DecodeOk(const Datagram& d, const Expect& e = kScene) {
  Message m;
  EXPECT_EQ(Decode(d.data(), d.size(), e, m), Reject::kNone);
  return m;
}

TEST(Wire, EveryMessageRoundTripsWithItsDocumentedSize) {
  EXPECT_EQ(EncodeHello().size(), 16u);
  EXPECT_EQ(DecodeOk(EncodeHello()).type, MessageType::kHello);

  Welcome w{4, 1, 20'000'000, 3, 1, Pace::kLockstep, 30'000'000'000};
  const Datagram welcome = EncodeWelcome(kScene.session, w);
  EXPECT_EQ(welcome.size(), 56u);
  const Message mw = DecodeOk(welcome, Expect{});  // the peer does not know the session yet
  EXPECT_EQ(mw.session, kScene.session);
  EXPECT_EQ(mw.welcome.n, 4u);
  EXPECT_EQ(mw.welcome.period_ns, 20'000'000);
  EXPECT_EQ(mw.welcome.N1, 3);
  EXPECT_EQ(mw.welcome.duration_ns, 30'000'000'000);

  MeasurementMsg x{7, 140'000'000, 155'000'000, false, {0.1, -0.2, 1e-300, -0.0}};
  const Datagram meas = EncodeMeasurement(kScene.session, x);
  EXPECT_EQ(meas.size(), 48u + 8 * 4);
  const Message mm = DecodeOk(meas);
  EXPECT_EQ(mm.measurement.k, 7);
  EXPECT_EQ(mm.measurement.sent_ns, 155'000'000);
  EXPECT_FALSE(mm.measurement.detected);
  EXPECT_EQ(mm.measurement.x, x.x);
  EXPECT_TRUE(std::signbit(mm.measurement.x[3]));

  const Datagram tick = EncodeTick(kScene.session, {9, 180'000'000});
  EXPECT_EQ(tick.size(), 32u);
  EXPECT_EQ(DecodeOk(tick).tick.k, 9);

  Command c{9, -5, {0.1 + 0.2}, {1, 2, 3, 4.5}};
  const Datagram cmd = EncodeCommand(kScene.session, c);
  EXPECT_EQ(cmd.size(), 40u + 8 * (1 + 4));
  const Message mc = DecodeOk(cmd);
  EXPECT_EQ(mc.command.u, c.u);
  EXPECT_EQ(mc.command.x_gain, c.x_gain);
  EXPECT_EQ(mc.command.peer_sent_ns, -5);
  c.x_gain.clear();
  EXPECT_EQ(EncodeCommand(kScene.session, c).size(), 48u);
  EXPECT_TRUE(DecodeOk(EncodeCommand(kScene.session, c)).command.x_gain.empty());

  const Datagram bye = EncodeBye(kScene.session, {2, 41});
  EXPECT_EQ(bye.size(), 32u);
  EXPECT_EQ(DecodeOk(bye).bye.last_k, 41);
}

TEST(Wire, TheBytesAreLittleEndianAsDocumented) {
  const Datagram t = EncodeTick(0x0102030405060708ULL, {0x1122, 1});
  const std::uint8_t head[] = {'T', 'W', 'I', 'N', 1, 0, 4, 0, 8, 7, 6, 5, 4, 3, 2, 1, 0x22, 0x11, 0};
  for (size_t i = 0; i < sizeof head; ++i) EXPECT_EQ(t[i], head[i]) << "byte " << i;
  // 1.0 is 0x3ff0000000000000
  const Datagram c = EncodeCommand(1, {0, 0, {1.0}, {}});
  EXPECT_EQ(c[39 + 8], 0x3f);
  EXPECT_EQ(c[38 + 8], 0xf0);
}

Reject Why(Datagram d, const Expect& e = kScene) {
  Message m;
  return Decode(d.data(), d.size(), e, m);
}

TEST(Wire, EveryMalformedDatagramIsRefusedWithItsReason) {
  const Datagram cmd = EncodeCommand(kScene.session, {3, 0, {0.5}, {}});
  EXPECT_EQ(Why(Datagram(cmd.begin(), cmd.begin() + 15)), Reject::kSize);
  EXPECT_EQ(Why(Datagram(cmd.begin(), cmd.end() - 1)), Reject::kSize);
  Datagram longer = cmd;
  longer.push_back(0);
  EXPECT_EQ(Why(longer), Reject::kSize);
  EXPECT_EQ(Why(Datagram(kMaxDatagramBytes + 1, 0)), Reject::kSize);
  Datagram d = cmd;
  d[0] = 'X';
  EXPECT_EQ(Why(d), Reject::kMagic);
  d = cmd;
  d[4] = 2;
  EXPECT_EQ(Why(d), Reject::kVersion);
  d = cmd;
  d[6] = 99;
  EXPECT_EQ(Why(d), Reject::kType);
  EXPECT_EQ(Why(cmd, Expect{1, 4, 1}), Reject::kSession);
  EXPECT_EQ(Why(EncodeCommand(kScene.session, {3, 0, {0.5, 0.5}, {}})), Reject::kSize);
  EXPECT_EQ(Why(cmd, Expect{kScene.session, 4, 2}), Reject::kSize);
  for (double bad : {std::nan(""), std::numeric_limits<double>::infinity()}) {
    EXPECT_EQ(Why(EncodeCommand(kScene.session, {3, 0, {bad}, {}})), Reject::kNotFinite);
    EXPECT_EQ(Why(EncodeCommand(kScene.session, {3, 0, {1}, {0, 0, bad, 0}})), Reject::kNotFinite);
    EXPECT_EQ(Why(EncodeMeasurement(kScene.session, {1, 0, 0, true, {bad, 0, 0, 0}})), Reject::kNotFinite);
  }
  // a measurement that says n = 3 in a datagram of n = 4's size
  Datagram m = EncodeMeasurement(kScene.session, {1, 0, 0, true, {0, 0, 0, 0}});
  m[44] = 3;
  EXPECT_EQ(Why(m), Reject::kDimension);
  Welcome huge{1000, 1, 1, 1, 1, Pace::kLockstep, 1};
  EXPECT_EQ(Why(EncodeWelcome(5, huge), Expect{}), Reject::kDimension);
}

}  // namespace
}  // namespace twin::network::wire
