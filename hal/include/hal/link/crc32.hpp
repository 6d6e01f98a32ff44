// CRC-32/ISO-HDLC (the Ethernet / zlib CRC): reflected polynomial 0xEDB88320,
// initial value 0xFFFFFFFF, final XOR 0xFFFFFFFF. Check value for the ASCII
// bytes "123456789" is 0xCBF43926.
//
// Table-driven by nibbles: a 16-entry table (64 bytes of flash) and two
// lookups per byte, a middle ground between the bitwise loop (8 iterations
// per byte) and the 1 KiB byte table. No heap, no state beyond one word.
#pragma once

#include <cstddef>
#include <cstdint>

namespace untangle {
namespace link {

/// Incremental CRC: update() any number of times, then value(). Splitting the
/// input anywhere gives the same value as one call over all of it.
class Crc32 {
 public:
  static constexpr uint32_t kInitial = 0xFFFFFFFFu;
  static constexpr uint32_t kFinalXor = 0xFFFFFFFFu;
  static constexpr uint32_t kCheckValue = 0xCBF43926u;  ///< CRC of "123456789"

  void reset() { state_ = kInitial; }
  void update(const uint8_t* data, std::size_t length);
  void update_byte(uint8_t byte);
  uint32_t value() const { return state_ ^ kFinalXor; }

 private:
  uint32_t state_ = kInitial;  // running register, before the final XOR
};

/// One-shot CRC-32/ISO-HDLC of a buffer (length 0 gives 0x00000000).
uint32_t crc32(const uint8_t* data, std::size_t length);

}  // namespace link
}  // namespace untangle
