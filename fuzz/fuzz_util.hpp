// Shared helpers of the libFuzzer targets (fuzz/README.md): a property check
// that traps, and the codec round trip every accepted message must survive.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "hal/link/link_codec.hpp"

namespace fuzz {

/// A broken property: say which, then trap (libFuzzer records the input).
#define FUZZ_CHECK(cond)                                                             \
  do {                                                                               \
    if (!(cond)) {                                                                   \
      std::fprintf(stderr, "fuzz property failed: %s (%s:%d)\n", #cond, __FILE__, __LINE__); \
      __builtin_trap();                                                              \
    }                                                                                \
  } while (0)

/// Reads the fuzzer's bytes front to back; past the end it gives zeros.
class ByteSource {
 public:
  ByteSource(const uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  bool empty() const { return pos_ >= size_; }
  std::size_t left() const { return size_ - pos_; }
  uint8_t u8() { return pos_ < size_ ? data_[pos_++] : 0u; }
  uint16_t u16() { return static_cast<uint16_t>(u8() | (u8() << 8)); }
  uint32_t u32() { return static_cast<uint32_t>(u16()) | (static_cast<uint32_t>(u16()) << 16); }
  /// Up to n bytes (fewer at the end); returns the count taken.
  std::size_t take(uint8_t* out, std::size_t n) {
    const std::size_t k = n < left() ? n : left();
    if (k != 0) std::memcpy(out, data_ + pos_, k);
    pos_ += k;
    return k;
  }

 private:
  const uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

template <typename Message> struct Payload {
  uint8_t bytes[untangle::link::MessageTraits<Message>::kPayloadSize];
  untangle::link::EncodeResult report;
};

/// The message's wire payload: the canonical form two messages are compared by.
template <typename Message> Payload<Message> payload_of(const Message& msg) {
  Payload<Message> p{};
  const std::size_t n = untangle::link::serialise_payload(msg, p.bytes, sizeof p.bytes, p.report);
  FUZZ_CHECK(n == sizeof p.bytes);
  return p;
}

/// An accepted message re-encodes without a clamped, NaN or invalid field,
/// the frame is accepted by a fresh decoder, and the message it gives back
/// serialises (and re-encodes) to the same bytes: decode . encode is the
/// identity on accepted messages.
template <typename Message> void check_round_trip(const Message& msg, uint16_t sequence) {
  using namespace untangle::link;
  uint8_t wire[kMaxWireFrameSize];
  const EncodeResult e = encode_frame(msg, TxHeader{sequence, false}, wire, sizeof wire);
  FUZZ_CHECK(e.length >= 2 && e.length <= sizeof wire);
  FUZZ_CHECK(e.clamped_fields == 0 && e.nan_fields == 0 && e.invalid_fields == 0);
  FUZZ_CHECK(wire[e.length - 1] == 0u);
  for (std::size_t k = 0; k + 1 < e.length; ++k) FUZZ_CHECK(wire[k] != 0u);

  LinkDecoder<Message> decoder;
  FUZZ_CHECK(decoder.decode(wire, e.length - 1) == RxStatus::kAccepted);
  FUZZ_CHECK(decoder.last_sequence() == sequence);
  const Payload<Message> a = payload_of(msg);
  const Payload<Message> b = payload_of(decoder.last_good());
  FUZZ_CHECK(std::memcmp(a.bytes, b.bytes, sizeof a.bytes) == 0);

  uint8_t wire2[kMaxWireFrameSize];
  const EncodeResult e2 = encode_frame(decoder.last_good(), TxHeader{sequence, false}, wire2, sizeof wire2);
  FUZZ_CHECK(e2.length == e.length && std::memcmp(wire, wire2, e.length) == 0);
}

}  // namespace fuzz
