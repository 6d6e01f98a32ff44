// COBS: decoding arbitrary bytes stays in bounds; encode -> decode is the
// identity, the encoding has no zero byte and keeps to its worst-case size.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "fuzz_util.hpp"
#include "hal/link/cobs.hpp"

using namespace untangle::link;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  constexpr std::size_t kMaxIn = 4096;
  if (size > kMaxIn) return 0;
  static uint8_t decoded[kMaxIn];
  static uint8_t encoded[cobs_max_encoded_size(kMaxIn)];
  static uint8_t back[kMaxIn];

  // Arbitrary input as an encoded frame: any status, never past the buffer.
  const CobsResult d = cobs_decode(data, size, decoded, sizeof decoded);
  if (d.status == CobsStatus::kOk) {
    FUZZ_CHECK(d.length < size || size == 0);  // decoding only removes code bytes
  } else {
    FUZZ_CHECK(d.length == 0);
  }
  // A too-small output is refused, not overrun (the fuzzer picks the room).
  if (size > 0) {
    const std::size_t room = data[0] % (size + 1);
    const CobsResult small = cobs_decode(data, size, decoded, room);
    FUZZ_CHECK(small.status != CobsStatus::kOk || small.length <= room);
  }

  // Arbitrary input as raw bytes: round trip.
  const CobsResult e = cobs_encode(data, size, encoded, sizeof encoded);
  FUZZ_CHECK(e.status == CobsStatus::kOk);
  FUZZ_CHECK(e.length >= 1 && e.length <= cobs_max_encoded_size(size));
  for (std::size_t k = 0; k < e.length; ++k) FUZZ_CHECK(encoded[k] != 0u);
  const CobsResult r = cobs_decode(encoded, e.length, back, sizeof back);
  FUZZ_CHECK(r.status == CobsStatus::kOk);
  FUZZ_CHECK(r.length == size);
  FUZZ_CHECK(size == 0 || std::memcmp(back, data, size) == 0);
  // The encoder asks for the worst-case room up front (cobs.cpp): that much
  // is enough, one byte less is refused cleanly and nothing is written.
  const std::size_t worst = cobs_max_encoded_size(size);
  const CobsResult tight = cobs_encode(data, size, encoded, worst);
  FUZZ_CHECK(tight.status == CobsStatus::kOk && tight.length == e.length);
  const CobsResult short_out = cobs_encode(data, size, encoded, worst - 1);
  FUZZ_CHECK(short_out.status == CobsStatus::kOutputTooSmall && short_out.length == 0);
  return 0;
}
