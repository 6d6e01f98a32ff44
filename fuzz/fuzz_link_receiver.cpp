// The byte-stream receivers of both messages fed arbitrary bytes in
// fuzzer-chosen chunks with ticks in between: no crash, no UB, the counters
// add up, and every accepted message survives encode -> decode unchanged.
#include <cstddef>
#include <cstdint>

#include "fuzz_util.hpp"
#include "hal/link/link_receiver.hpp"

using namespace untangle::link;

namespace {

template <typename Message> void run(const uint8_t* data, std::size_t size, uint32_t timeout) {
  LinkReceiver<Message> rx(timeout);
  fuzz::ByteSource src(data, size);
  uint32_t accepted = 0;
  uint32_t frames = 0;
  while (!src.empty()) {
    // A control byte: chunk length (0..63) and a tick after it or not.
    const uint8_t control = src.u8();
    std::size_t chunk = control & 0x3Fu;
    while (chunk-- > 0 && !src.empty()) {
      const RxStatus s = rx.feed(src.u8());
      if (s == RxStatus::kPending) continue;
      ++frames;
      if (s == RxStatus::kAccepted) {
        ++accepted;
        FUZZ_CHECK(rx.has_message());
        FUZZ_CHECK(!rx.link_timed_out());
        FUZZ_CHECK(rx.ticks_since_good() == 0);
        fuzz::check_round_trip(rx.last_good(), rx.last_sequence());
      }
    }
    if (control & 0x40u) rx.tick();
    if (control & 0x80u) {
      rx.tick();
      rx.tick();
    }
  }
  const LinkStats& st = rx.stats();
  FUZZ_CHECK(st.frames_accepted == accepted);
  FUZZ_CHECK(st.frames_accepted + st.rejected_total() == frames);
  FUZZ_CHECK(rx.has_message() == (accepted > 0));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  if (size > 8192) return 0;
  run<PlannerCommand>(data, size, 100);
  run<BoardStatus>(data, size, 3);
  return 0;
}
