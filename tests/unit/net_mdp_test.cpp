#include <gtest/gtest.h>

#include "common/net/frames.hpp"
#include "common/net/mdp.hpp"
#include "common/net/status.hpp"

namespace travel::net {
namespace {

using namespace std::chrono_literals;

TEST(NetMdp, PollTimeoutCountsDownToTheNextHeartbeatAndNeverGoesNegative) {
  auto now = mdp::Clock::now();
  EXPECT_EQ(mdp::poll_timeout_until(now + 250ms, now), 250ms);
  EXPECT_EQ(mdp::poll_timeout_until(now + 1500us, now), 2ms);  // rounded up: never wake early
  EXPECT_EQ(mdp::poll_timeout_until(now - 10ms, now), 0ms);
}

// What the broker does with the expiry: net_broker_test.cpp's BrokerHeartbeat times it.
TEST(NetMdp, HeartbeatExpiryIsLivenessTimesInterval) {
  EXPECT_EQ((mdp::Heartbeat{100ms, 4}.expiry()), 400ms);
  EXPECT_EQ((mdp::Heartbeat{30ms, 7}.expiry()), 210ms);
}

TEST(NetMdp, CommandsHaveTheirProtocolNames) {
  EXPECT_EQ(mdp::to_string(mdp::WorkerCommand::kReady), "READY");
  EXPECT_EQ(mdp::to_string(mdp::WorkerCommand::kDisconnect), "DISCONNECT");
  EXPECT_EQ(mdp::to_string(mdp::ClientCommand::kReply), "REPLY");
  EXPECT_EQ(mdp::to_string(static_cast<mdp::WorkerCommand>(0x7f)), "UNKNOWN");
}

TEST(NetFrames, CommandByteNeedsAOneByteFrame) {
  EXPECT_EQ(command_byte(make_command_frame(0x04)), 0x04);
  EXPECT_FALSE(command_byte(make_frame("")).has_value());
  EXPECT_FALSE(command_byte(make_frame("ab")).has_value());
}

TEST(NetFrames, PrintableShowsTextAsIsAndBinaryAsHex) {
  EXPECT_EQ(printable("echo"), "echo");
  EXPECT_EQ(printable(std::string_view("\x00\x6b\x8b", 3)), "0x006b8b");
  EXPECT_EQ(printable(""), "0x");
}

TEST(NetStatus, DescribeDropsTheEnumPrefix) {
  EXPECT_EQ(describe(make_status(travel::v1::STATUS_CODE_DEADLINE_EXCEEDED, "too slow")),
            "DEADLINE_EXCEEDED: too slow");
  EXPECT_EQ(describe(make_status(travel::v1::STATUS_CODE_OK, "")), "OK");
}

}  // namespace
}  // namespace travel::net
