#include "hal/link/crc32.hpp"

namespace untangle {
namespace link {
namespace {

// Entry n is the reflected CRC of the byte n: the result of shifting n
// through the register eight times. Built at compile time so the table is
// provably the polynomial's and lives in flash. A byte table (1 KB) rather
// than a nibble table (64 B): one lookup per byte instead of two, which the
// board pays on every frame it receives and sends (a 245-byte command frame
// per tick: about 1,600 instructions less on the Cortex-M4F).
constexpr uint32_t kReflectedPoly = 0xEDB88320u;

constexpr uint32_t byte_entry(uint32_t n) {
  uint32_t r = n;
  for (int bit = 0; bit < 8; ++bit) {
    r = (r & 1u) != 0u ? (r >> 1) ^ kReflectedPoly : r >> 1;
  }
  return r;
}

struct ByteTable {
  uint32_t entry[256];
};

constexpr ByteTable make_byte_table() {
  ByteTable t{};
  for (uint32_t n = 0; n < 256u; ++n) t.entry[n] = byte_entry(n);
  return t;
}

constexpr ByteTable kTable = make_byte_table();
static_assert(kTable.entry[1] == 0x77073096u, "byte table does not match the ISO-HDLC polynomial");
static_assert(kTable.entry[128] == kReflectedPoly, "byte table does not match the ISO-HDLC polynomial");
static_assert(kTable.entry[255] == 0x2D02EF8Du, "byte table does not match the ISO-HDLC polynomial");

// The CRC is reflected: the byte enters at the register's low end.
uint32_t step_byte(uint32_t state, uint8_t byte) { return (state >> 8) ^ kTable.entry[(state ^ byte) & 0xFFu]; }

}  // namespace

void Crc32::update_byte(uint8_t byte) { state_ = step_byte(state_, byte); }

void Crc32::update(const uint8_t* data, std::size_t length) {
  if (data == nullptr) return;
  uint32_t s = state_;
  for (std::size_t i = 0; i < length; ++i) s = step_byte(s, data[i]);
  state_ = s;
}

uint32_t crc32(const uint8_t* data, std::size_t length) {
  Crc32 c;
  c.update(data, length);
  return c.value();
}

}  // namespace link
}  // namespace untangle
