// SocketCanTransport on a host whose kernel has no CAN: open() fails with a clear status
// (never blocks, never half-opens), and the same send/receive code runs over a
// socketpair(AF_UNIX, SOCK_SEQPACKET) carrying 16-byte struct can_frame messages: the
// byte layout, batches larger than one recvmmsg, malformed messages, a full queue.

#include <linux/can.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cstring>
#include <ctime>

#include <gtest/gtest.h>

#include "socketcan/socketcan_transport.hpp"

namespace concerto::socketcan {
namespace {

TEST(CanSocketCanTransport, BadConfigurationIsRejectedBeforeAnySystemCall) {
  SocketCanTransport t;
  SocketCanConfig c;
  c.interface = "";
  EXPECT_EQ(t.open(c), TransportStatus::kBadConfig);
  c.interface = "a_name_longer_than_ifnamsiz";
  EXPECT_EQ(t.open(c), TransportStatus::kBadConfig);
  c.interface = "can0";
  const std::array<std::uint8_t, 2> nodes = {1, 128};  // 128 is not a CANopen node id
  c.node_ids = nodes;
  EXPECT_EQ(t.open(c), TransportStatus::kBadConfig);
  EXPECT_FALSE(t.is_open());
}

TEST(CanSocketCanTransport, MissingInterfaceOrKernelSupportGivesAClearStatus) {
  SocketCanTransport t;
  SocketCanConfig c;
  c.interface = "nocan7";
  const std::array<std::uint8_t, 3> nodes = {1, 2, 3};
  c.node_ids = nodes;
  const TransportStatus s = t.open(c);
  // Without CAN in the kernel socket(PF_CAN) fails; with it, the interface does not exist.
  EXPECT_TRUE(s == TransportStatus::kNoCanSupport || s == TransportStatus::kNoSuchInterface) << to_string(s);
  EXPECT_NE(t.last_errno(), 0);
  EXPECT_FALSE(t.is_open());
  const std::array<CanFrame, 1> out{};
  std::size_t sent = 1;
  EXPECT_EQ(t.send(out, sent), TransportStatus::kNotOpen);
  EXPECT_EQ(sent, 0u);
  EXPECT_EQ(t.counters().tx_dropped, 1u);
  std::array<CanFrame, 1> in{};
  std::size_t received = 1;
  EXPECT_EQ(t.receive(in, received), TransportStatus::kNotOpen);
  EXPECT_EQ(received, 0u);
}

class SocketPairTransport : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(::socketpair(AF_UNIX, SOCK_SEQPACKET, 0, fds_.data()), 0);
    ASSERT_EQ(transport_.adopt(fds_[0], true), TransportStatus::kOk);
  }
  void TearDown() override { ::close(fds_[1]); }  // fds_[0] belongs to the transport

  void peer_write(const void* bytes, std::size_t size) {
    ASSERT_EQ(::send(fds_[1], bytes, size, 0), static_cast<ssize_t>(size));
  }
  void peer_write_frame(std::uint32_t id, std::uint8_t dlc, std::uint8_t fill) {
    can_frame k{};
    k.can_id = id;
    k.can_dlc = dlc;
    std::memset(k.data, fill, sizeof k.data);
    peer_write(&k, sizeof k);
  }

  std::array<int, 2> fds_{-1, -1};
  SocketCanTransport transport_;
};

TEST_F(SocketPairTransport, SendsTheKernelFrameLayout) {
  std::array<CanFrame, 2> out{};
  out[0].id = 0x201;
  out[0].len = 6;
  out[0].data = {0x0F, 0x00, 0x78, 0x56, 0x34, 0x12, 0, 0};
  out[1].id = 0x080;
  out[1].len = 0;
  std::size_t sent = 0;
  ASSERT_EQ(transport_.send(out, sent), TransportStatus::kOk);
  EXPECT_EQ(sent, 2u);
  std::array<std::uint8_t, 32> raw{};
  ASSERT_EQ(::recv(fds_[1], raw.data(), raw.size(), 0), 16);
  // can_id @0 (u32, host order = little endian here), len @4, data @8 (CANOPEN.md).
  EXPECT_EQ(raw[0], 0x01);
  EXPECT_EQ(raw[1], 0x02);
  EXPECT_EQ(raw[4], 6);
  EXPECT_EQ(raw[8], 0x0F);
  EXPECT_EQ(raw[10], 0x78);
  EXPECT_EQ(raw[13], 0x12);
  ASSERT_EQ(::recv(fds_[1], raw.data(), raw.size(), 0), 16);
  EXPECT_EQ(raw[0], 0x80);
  EXPECT_EQ(raw[4], 0);
  EXPECT_EQ(transport_.counters().frames_sent, 2u);
}

TEST_F(SocketPairTransport, DrainsMoreThanOneBatchAndStampsFrames) {
  timespec before{};
  clock_gettime(CLOCK_REALTIME, &before);
  constexpr std::size_t kFrames = SocketCanTransport::kBatch + 5;
  for (std::size_t i = 0; i < kFrames; ++i) peer_write_frame(0x180 + static_cast<std::uint32_t>(i % 100), 8, static_cast<std::uint8_t>(i));
  std::array<CanFrame, 64> in{};
  std::size_t received = 0;
  ASSERT_EQ(transport_.receive(in, received), TransportStatus::kOk);
  ASSERT_EQ(received, kFrames);
  EXPECT_EQ(in[0].id, 0x180u);
  EXPECT_EQ(in[kFrames - 1].data[3], static_cast<std::uint8_t>(kFrames - 1));
  EXPECT_EQ(in[kFrames - 1].len, 8);
  // SO_TIMESTAMPNS: the kernel's CLOCK_REALTIME at queueing, not before this test started.
  const std::int64_t before_ns = static_cast<std::int64_t>(before.tv_sec) * 1'000'000'000 + before.tv_nsec;
  EXPECT_GE(in[0].stamp_ns, before_ns);
  EXPECT_LT(in[0].stamp_ns, before_ns + 60'000'000'000);
  // Nothing left: the next drain is empty and does not block.
  ASSERT_EQ(transport_.receive(in, received), TransportStatus::kOk);
  EXPECT_EQ(received, 0u);
}

TEST_F(SocketPairTransport, MalformedMessagesAreDroppedAndCounted) {
  peer_write_frame(0x181, 8, 1);
  const std::array<std::uint8_t, 12> short_message{};
  peer_write(short_message.data(), short_message.size());  // not a whole frame
  const std::array<std::uint8_t, 24> long_message{};
  peer_write(long_message.data(), long_message.size());  // truncated to 16: MSG_TRUNC
  peer_write_frame(0x182, 9, 2);                         // dlc beyond classic CAN
  peer_write_frame(0x183, 2, 3);
  std::array<CanFrame, 8> in{};
  std::size_t received = 0;
  ASSERT_EQ(transport_.receive(in, received), TransportStatus::kOk);
  ASSERT_EQ(received, 2u);
  EXPECT_EQ(in[0].id, 0x181u);
  EXPECT_EQ(in[1].id, 0x183u);
  EXPECT_EQ(in[1].len, 2);
  EXPECT_EQ(transport_.counters().rx_malformed, 3u);
  EXPECT_EQ(transport_.counters().frames_received, 2u);
}

TEST_F(SocketPairTransport, AFullQueueDropsAndCountsWithoutBlocking) {
  const int small = 1;  // the kernel rounds up to its minimum: a few frames fit
  ASSERT_EQ(::setsockopt(fds_[0], SOL_SOCKET, SO_SNDBUF, &small, sizeof small), 0);
  std::array<CanFrame, 16> out{};
  for (CanFrame& f : out) {
    f.id = 0x201;
    f.len = 8;
  }
  std::uint64_t attempted = 0;
  TransportStatus s = TransportStatus::kOk;
  for (int call = 0; call < 1000 && s == TransportStatus::kOk; ++call) {
    std::size_t sent = 0;
    s = transport_.send(out, sent);
    attempted += out.size();
  }
  ASSERT_EQ(s, TransportStatus::kTxQueueFull);  // nobody reads the peer: the queue fills
  const TransportCounters& c = transport_.counters();
  EXPECT_GE(c.tx_queue_full, 1u);
  EXPECT_GT(c.tx_dropped, 0u);
  EXPECT_EQ(c.frames_sent + c.tx_dropped, attempted);
  // Dropped frames are gone, not queued for later: the peer reads exactly frames_sent.
  std::uint64_t at_peer = 0;
  std::array<std::uint8_t, 16> raw{};
  while (::recv(fds_[1], raw.data(), raw.size(), MSG_DONTWAIT) == 16) ++at_peer;
  EXPECT_EQ(at_peer, c.frames_sent);
  // With room again (the peer read everything), the same transport sends again.
  std::size_t sent = 0;
  EXPECT_EQ(transport_.send(std::span<const CanFrame>(out.data(), 2), sent), TransportStatus::kOk);
  EXPECT_EQ(sent, 2u);
}

TEST_F(SocketPairTransport, OverlongFrameIsDroppedOthersSent) {
  std::array<CanFrame, 2> out{};
  out[0].id = 0x201;
  out[0].len = 9;
  out[1].id = 0x202;
  out[1].len = 1;
  std::size_t sent = 0;
  EXPECT_EQ(transport_.send(out, sent), TransportStatus::kBadFrame);
  EXPECT_EQ(sent, 1u);
  EXPECT_EQ(transport_.counters().tx_dropped, 1u);
  can_frame k{};
  ASSERT_EQ(::recv(fds_[1], &k, sizeof k, 0), 16);
  EXPECT_EQ(k.can_id, 0x202u);
}

TEST(CanTransportStatus, EveryStatusHasAMessage) {
  EXPECT_STREQ(to_string(TransportStatus::kOk), "ok");
  EXPECT_NE(std::strstr(to_string(TransportStatus::kTxQueueFull), "ENOBUFS"), nullptr);
  EXPECT_NE(std::strstr(to_string(TransportStatus::kNetworkDown), "ENETDOWN"), nullptr);
  EXPECT_NE(std::strstr(to_string(TransportStatus::kNoCanSupport), "no CAN"), nullptr);
}

}  // namespace
}  // namespace concerto::socketcan
