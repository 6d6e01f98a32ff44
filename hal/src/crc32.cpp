#include "hal/link/crc32.hpp"

namespace untangle {
namespace link {
namespace {

// Entry n is the reflected CRC of the 4-bit value n: the result of shifting n
// through the register four times. Built at compile time so the table is
// provably the polynomial's and lives in flash.
constexpr uint32_t kReflectedPoly = 0xEDB88320u;

constexpr uint32_t nibble_entry(uint32_t n) {
  uint32_t r = n;
  for (int bit = 0; bit < 4; ++bit) {
    r = (r & 1u) != 0u ? (r >> 1) ^ kReflectedPoly : r >> 1;
  }
  return r;
}

struct NibbleTable {
  uint32_t entry[16];
};

constexpr NibbleTable make_nibble_table() {
  NibbleTable t{};
  for (uint32_t n = 0; n < 16u; ++n) t.entry[n] = nibble_entry(n);
  return t;
}

constexpr NibbleTable kTable = make_nibble_table();
static_assert(kTable.entry[1] == 0x1DB71064u, "nibble table does not match the ISO-HDLC polynomial");
static_assert(kTable.entry[8] == kReflectedPoly, "nibble table does not match the ISO-HDLC polynomial");

// Low nibble first: the CRC is reflected, so bits enter least significant first.
uint32_t step_byte(uint32_t state, uint8_t byte) {
  state ^= byte;
  state = (state >> 4) ^ kTable.entry[state & 0x0Fu];
  state = (state >> 4) ^ kTable.entry[state & 0x0Fu];
  return state;
}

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
