// One frame through LinkDecoder for each message type. The first input byte
// picks the form of the rest:
//   bit 0 clear: the rest is an encoded frame as on the wire (delimiter stripped);
//   bit 0 set:   the rest is a raw frame body (header + payload): its CRC is
//                computed and appended and the whole COBS-encoded here, so the
//                fuzzer gets past the integrity check and reaches the parser.
// Property: an accepted frame's message encodes -> decodes to the same
// message, the re-encoded frame is accepted too, and encoding it is stable.
#include <cstddef>
#include <cstdint>

#include "fuzz_util.hpp"
#include "hal/link/cobs.hpp"
#include "hal/link/crc32.hpp"

using namespace untangle::link;

namespace {

template <typename Message> void decode_one(const uint8_t* frame, std::size_t length) {
  LinkDecoder<Message> decoder;
  const RxStatus s = decoder.decode(frame, length);
  FUZZ_CHECK(decoder.stats().frames_accepted + decoder.stats().rejected_total() == 1u);
  if (s != RxStatus::kAccepted) {
    FUZZ_CHECK(!decoder.has_message());
    return;
  }
  FUZZ_CHECK(decoder.has_message());
  fuzz::check_round_trip(decoder.last_good(), decoder.last_sequence());
  // The same frame again is a duplicate, and the message stays.
  const fuzz::Payload<Message> before = fuzz::payload_of(decoder.last_good());
  FUZZ_CHECK(decoder.decode(frame, length) == RxStatus::kDuplicateSeq);
  const fuzz::Payload<Message> after = fuzz::payload_of(decoder.last_good());
  FUZZ_CHECK(std::memcmp(before.bytes, after.bytes, sizeof before.bytes) == 0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  if (size < 1 || size > 1024) return 0;
  const uint8_t mode = data[0];
  const uint8_t* rest = data + 1;
  std::size_t n = size - 1;
  static uint8_t raw[1024 + kCrcSize];
  static uint8_t encoded[cobs_max_encoded_size(sizeof raw)];
  if (mode & 1u) {
    std::memcpy(raw, rest, n);
    const uint32_t crc = crc32(raw, n);
    for (std::size_t k = 0; k < kCrcSize; ++k) raw[n + k] = static_cast<uint8_t>(crc >> (8 * k));
    const CobsResult c = cobs_encode(raw, n + kCrcSize, encoded, sizeof encoded);
    FUZZ_CHECK(c.status == CobsStatus::kOk);
    rest = encoded;
    n = c.length;
  }
  decode_one<PlannerCommand>(rest, n);
  decode_one<BoardStatus>(rest, n);
  return 0;
}
