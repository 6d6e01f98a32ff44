// Byte-stream side of the planner link: splits the stream at zero bytes,
// decodes each frame, keeps the last good message and watches for a link
// timeout. Call feed() for every received byte (any context that owns the
// receiver, e.g. draining a UART ring buffer at the start of a tick) and
// tick() once per control tick.
//
// Time is counted in control ticks, never in float seconds.
#pragma once

#include <cstddef>
#include <cstdint>

#include "hal/link/link_codec.hpp"

namespace untangle {
namespace link {

template <typename Message> class LinkReceiver {
 public:
  /// `timeout_ticks`: ticks without an accepted frame after which the link is
  /// timed out; 0 is taken as 1 (a zero timeout would never be live).
  explicit LinkReceiver(uint32_t timeout_ticks);

  /// One received byte. Returns kPending unless this byte ended a frame, then
  /// that frame's status. A zero byte ends a frame; empty frames (two zeros in
  /// a row, or a leading zero a sender uses to flush the line) are ignored.
  RxStatus feed(uint8_t byte);
  /// A run of received bytes; returns how many frames were accepted.
  uint32_t feed(const uint8_t* bytes, std::size_t length);

  /// One control tick has passed.
  void tick();

  /// True before the first good frame and once timeout_ticks have passed
  /// without one. The caller then runs damped_hold_command() and reports
  /// kFaultLinkTimeout; the next good frame makes the link live again.
  bool link_timed_out() const { return timed_out_; }
  uint32_t ticks_since_good() const { return ticks_since_good_; }
  uint32_t timeout_ticks() const { return timeout_ticks_; }

  bool has_message() const { return decoder_.has_message(); }
  /// The last accepted message (value-initialised before the first one).
  const Message& last_good() const { return decoder_.last_good(); }
  uint16_t last_sequence() const { return decoder_.last_sequence(); }
  const LinkStats& stats() const { return decoder_.stats(); }

 private:
  RxStatus end_of_frame();

  LinkDecoder<Message> decoder_;
  uint8_t frame_[kMaxEncodedFrameSize] = {};  // one encoded frame, delimiter excluded
  std::size_t fill_ = 0;
  bool overlong_ = false;  // dropping bytes until the next delimiter
  uint32_t timeout_ticks_;
  uint32_t ticks_since_good_ = 0;
  bool timed_out_ = true;
};

extern template class LinkReceiver<PlannerCommand>;
extern template class LinkReceiver<BoardStatus>;

}  // namespace link
}  // namespace untangle
