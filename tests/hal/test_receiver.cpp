// Stream receiver: framing on zero bytes, resynchronisation after garbage,
// frames split across calls and back to back, over-long frames dropped and
// counted, and the link timeout with recovery.
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

#include "hal/link/link_receiver.hpp"
#include "link_test_support.hpp"

#include <CppUTest/TestHarness.h>

using namespace untangle::link;
using namespace link_test;

namespace {

using Bytes = std::vector<uint8_t>;
using CommandReceiver = LinkReceiver<PlannerCommand>;

RxStatus feed_all(CommandReceiver& rx, const Bytes& bytes) {
  RxStatus last = RxStatus::kPending;
  for (uint8_t b : bytes) {
    const RxStatus s = rx.feed(b);
    if (s != RxStatus::kPending) last = s;
  }
  return last;
}

Bytes concat(Bytes a, const Bytes& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

PlannerCommand command_with_phase(float phase) {
  PlannerCommand c = sample_command();
  c.legs[0].gait_phase = phase;
  return c;
}

}  // namespace

TEST_GROUP(Receiver){};

TEST(Receiver, GarbageBeforeAFrameIsCountedThenTheFrameIsAccepted) {
  CommandReceiver rx(100);
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> byte(1, 255);
  Bytes garbage(40);
  for (auto& b : garbage) b = static_cast<uint8_t>(byte(rng));
  // Line noise, a delimiter, then a real frame: the noise is one rejected
  // frame, and the zero puts the receiver back in step.
  const RxStatus noise = feed_all(rx, concat(garbage, Bytes{0x00}));
  CHECK(noise != RxStatus::kAccepted && noise != RxStatus::kPending);
  LONGS_EQUAL(1, rx.stats().rejected_total());
  CHECK(feed_all(rx, wire_frame(sample_command(), 5)) == RxStatus::kAccepted);
  CHECK(rx.has_message());
  LONGS_EQUAL(5, rx.last_sequence());
  CHECK_FALSE(rx.link_timed_out());
}

TEST(Receiver, EmptyFramesAreIgnored) {
  CommandReceiver rx(100);
  const Bytes zeros(10, 0x00);
  CHECK(feed_all(rx, zeros) == RxStatus::kPending);
  LONGS_EQUAL(0, rx.stats().rejected_total());
  // A sender may lead each frame with a zero to flush a half-received one.
  CHECK(feed_all(rx, concat(Bytes{0x00}, wire_frame(sample_command(), 1))) == RxStatus::kAccepted);
}

TEST(Receiver, FrameSplitAcrossCallsAndTicks) {
  CommandReceiver rx(100);
  const Bytes w = wire_frame(sample_command(), 77);
  const std::size_t half = w.size() / 2;
  for (std::size_t i = 0; i < half; ++i) CHECK(rx.feed(w[i]) == RxStatus::kPending);
  rx.tick();
  rx.tick();
  LONGS_EQUAL(0, rx.feed(w.data() + half, w.size() - half - 1));  // all but the delimiter
  CHECK_FALSE(rx.has_message());
  CHECK(rx.feed(w.back()) == RxStatus::kAccepted);
  LONGS_EQUAL(77, rx.last_sequence());
}

TEST(Receiver, BackToBackFramesAllAccepted) {
  CommandReceiver rx(100);
  const Bytes stream =
      concat(concat(wire_frame(command_with_phase(0.1f), 1), wire_frame(command_with_phase(0.2f), 2)),
             wire_frame(command_with_phase(0.3f), 3));
  LONGS_EQUAL(3, rx.feed(stream.data(), stream.size()));
  LONGS_EQUAL(3, rx.stats().frames_accepted);
  LONGS_EQUAL(3, rx.last_sequence());
  DOUBLES_EQUAL(0.3, static_cast<double>(rx.last_good().legs[0].gait_phase), 0.5e-4);
}

TEST(Receiver, CorruptFrameInAStreamDoesNotDisturbItsNeighbours) {
  CommandReceiver rx(100);
  Bytes middle = wire_frame(command_with_phase(0.5f), 2);
  middle[20] = static_cast<uint8_t>(middle[20] == 0x01 ? 0x02 : 0x01);  // still non-zero: a CRC failure
  const Bytes stream = concat(concat(wire_frame(command_with_phase(0.1f), 1), middle),
                              wire_frame(command_with_phase(0.3f), 3));
  LONGS_EQUAL(2, rx.feed(stream.data(), stream.size()));
  LONGS_EQUAL(1, rx.stats().rejected_total());
}

TEST(Receiver, OverlongFrameIsDroppedAndCountedOnce) {
  CommandReceiver rx(100);
  const Bytes long_run(kMaxEncodedFrameSize + 200, 0x42);
  for (uint8_t b : long_run) CHECK(rx.feed(b) == RxStatus::kPending);
  CHECK(rx.feed(0x00) == RxStatus::kOverlongFrame);
  LONGS_EQUAL(1, rx.stats().overlong_frame);
  LONGS_EQUAL(1, rx.stats().rejected_total());
  // Exactly one byte more than the buffer is also over-long.
  const Bytes just_over(kMaxEncodedFrameSize + 1, 0x42);
  CHECK(feed_all(rx, concat(just_over, Bytes{0x00})) == RxStatus::kOverlongFrame);
  LONGS_EQUAL(2, rx.stats().overlong_frame);
  // The receiver is back in step.
  CHECK(feed_all(rx, wire_frame(sample_command(), 1)) == RxStatus::kAccepted);
}

TEST(Receiver, LargestValidFrameFitsTheBuffer) {
  // The buffer is the COBS bound of the largest raw frame, so any valid frame fits.
  static_assert(kMaxEncodedFrameSize == cobs_max_encoded_size(kMaxRawFrameSize), "buffer bound");
  CommandReceiver rx(100);
  const Bytes w = wire_frame(sample_command(), 0x0101);
  CHECK(w.size() - 1 <= kMaxEncodedFrameSize);
  CHECK(feed_all(rx, w) == RxStatus::kAccepted);
}

TEST(Receiver, TimesOutAfterNTicksAndRecoversOnTheNextGoodFrame) {
  const uint32_t timeout = 5;
  CommandReceiver rx(timeout);
  CHECK(rx.link_timed_out());  // no planner yet: safe mode from boot
  const PlannerCommand c = sample_command();
  CHECK(feed_all(rx, wire_frame(c, 100)) == RxStatus::kAccepted);
  CHECK_FALSE(rx.link_timed_out());
  for (uint32_t t = 1; t < timeout; ++t) {
    rx.tick();
    CHECK_FALSE(rx.link_timed_out());
  }
  rx.tick();
  CHECK(rx.link_timed_out());
  LONGS_EQUAL(timeout, rx.ticks_since_good());
  LONGS_EQUAL(1, rx.stats().timeouts);
  // The last good command is still there for reporting; the caller runs the hold.
  CHECK(rx.has_message());
  CHECK(rx.last_good().mode == BoardMode::kWalk);
  for (int t = 0; t < 50; ++t) rx.tick();
  LONGS_EQUAL(1, rx.stats().timeouts);  // one outage, one count
  // Rejected frames do not revive the link.
  CHECK(feed_all(rx, Bytes{0x05, 0x01, 0x00}) == RxStatus::kBadCobs);
  CHECK(rx.link_timed_out());
  CHECK(feed_all(rx, wire_frame(c, 101)) == RxStatus::kAccepted);
  CHECK_FALSE(rx.link_timed_out());
  LONGS_EQUAL(0, rx.ticks_since_good());
}

TEST(Receiver, GoodFramesKeepTheLinkAlive) {
  CommandReceiver rx(3);
  const PlannerCommand c = sample_command();
  for (uint16_t seq = 0; seq < 20; ++seq) {
    CHECK(feed_all(rx, wire_frame(c, seq)) == RxStatus::kAccepted);
    rx.tick();
    rx.tick();
    CHECK_FALSE(rx.link_timed_out());
  }
  LONGS_EQUAL(0, rx.stats().timeouts);
}

TEST(Receiver, RepeatedFrameNeitherKeepsNorRevivesTheLink) {
  // A hung planner re-sending its last frame must leave the board in its hold.
  CommandReceiver rx(3);
  const Bytes w = wire_frame(sample_command(), 9);
  CHECK(feed_all(rx, w) == RxStatus::kAccepted);
  for (int t = 0; t < 10; ++t) {
    rx.tick();
    CHECK(feed_all(rx, w) == RxStatus::kDuplicateSeq);
  }
  CHECK(rx.link_timed_out());
  LONGS_EQUAL(10, rx.stats().duplicate_seq);
}

TEST(Receiver, AfterATimeoutTheWindowWidensUntilTheNextGoodFrame) {
  CommandReceiver rx(2);
  const PlannerCommand c = sample_command();
  CHECK(feed_all(rx, wire_frame(c, 10)) == RxStatus::kAccepted);
  const Bytes far_ahead = wire_frame(c, 10 + 5000);
  CHECK(feed_all(rx, far_ahead) == RxStatus::kStaleSeq);  // live link: outside kSeqWindow
  rx.tick();
  rx.tick();
  CHECK(rx.link_timed_out());
  // Behind (or more than half the space ahead) stays stale even now.
  CHECK(feed_all(rx, wire_frame(c, 9)) == RxStatus::kStaleSeq);
  CHECK(feed_all(rx, wire_frame(c, static_cast<uint16_t>(10 + kSeqResyncWindow + 1))) == RxStatus::kStaleSeq);
  CHECK(rx.link_timed_out());
  // The planner kept counting during the outage; the board picks it up again.
  CHECK(feed_all(rx, far_ahead) == RxStatus::kAccepted);
  CHECK_FALSE(rx.link_timed_out());
  CHECK(feed_all(rx, wire_frame(c, 10 + 5000 + kSeqWindow + 1)) == RxStatus::kStaleSeq);  // narrow again
  LONGS_EQUAL(0, rx.stats().restarts);
}

TEST(Receiver, ZeroTimeoutIsTakenAsOneTick) {
  CommandReceiver rx(0);
  LONGS_EQUAL(1, rx.timeout_ticks());
  CHECK(feed_all(rx, wire_frame(sample_command(), 1)) == RxStatus::kAccepted);
  CHECK_FALSE(rx.link_timed_out());
  rx.tick();
  CHECK(rx.link_timed_out());
}

TEST(Receiver, StatusReceiverOnThePlannerSide) {
  LinkReceiver<BoardStatus> rx(10);
  uint8_t wire[kMaxWireFrameSize];
  const EncodeResult e = encode_frame(sample_status(), TxHeader{3, true}, wire, sizeof wire);
  LONGS_EQUAL(1, rx.feed(wire, e.length));
  LONGS_EQUAL(42, rx.last_good().rx_rejected_frames);
}
