// Little-endian fields in a caller's fixed buffer, one byte at a time: no
// reliance on host endianness, struct layout or alignment. A write past the
// capacity or a read past the end is dropped and remembered (ok() is false),
// so a layout mistake shows up as a failed encode or decode, never as memory
// damage. Shared by the planner link and the replay file.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace untangle {
namespace bytes {

inline uint32_t float_bits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}
inline float bits_float(uint32_t u) {
  float f;
  std::memcpy(&f, &u, sizeof f);
  return f;
}

class ByteWriter {
 public:
  ByteWriter(uint8_t* buf, std::size_t capacity) : buf_(buf), capacity_(capacity) {}
  void u8(uint8_t v) {
    if (pos_ >= capacity_) {
      ok_ = false;
      return;
    }
    buf_[pos_++] = v;
  }
  void u16(uint16_t v) {
    u8(static_cast<uint8_t>(v & 0xFFu));
    u8(static_cast<uint8_t>(v >> 8));
  }
  void u32(uint32_t v) {
    u16(static_cast<uint16_t>(v & 0xFFFFu));
    u16(static_cast<uint16_t>(v >> 16));
  }
  // Two's complement by modular conversion to unsigned (well defined in C++).
  void i16(int32_t v) { u16(static_cast<uint16_t>(static_cast<uint32_t>(v) & 0xFFFFu)); }
  void i32(int32_t v) { u32(static_cast<uint32_t>(v)); }
  void f32(float v) { u32(float_bits(v)); }
  void raw(const uint8_t* p, std::size_t n) {
    for (std::size_t k = 0; k < n; ++k) u8(p[k]);
  }
  bool ok() const { return ok_; }
  std::size_t position() const { return pos_; }
  const uint8_t* data() const { return buf_; }

 private:
  uint8_t* buf_;
  std::size_t capacity_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

class ByteReader {
 public:
  ByteReader(const uint8_t* buf, std::size_t length) : buf_(buf), length_(length) {}
  uint8_t u8() {
    if (pos_ >= length_) {
      ok_ = false;
      return 0;
    }
    return buf_[pos_++];
  }
  uint16_t u16() {
    const uint32_t lo = u8();
    const uint32_t hi = u8();
    return static_cast<uint16_t>(lo | (hi << 8));
  }
  uint32_t u32() {
    const uint32_t lo = u16();
    const uint32_t hi = u16();
    return lo | (hi << 16);
  }
  // Sign from the top bit explicitly: converting an out-of-range unsigned to
  // a signed type is implementation-defined before C++20.
  int16_t i16() {
    const int32_t v = u16();
    return static_cast<int16_t>(v >= 0x8000 ? v - 0x10000 : v);
  }
  int32_t i32() {
    const uint32_t v = u32();
    return v >= 0x80000000u ? -static_cast<int32_t>(~v) - 1 : static_cast<int32_t>(v);
  }
  float f32() { return bits_float(u32()); }
  bool ok() const { return ok_; }
  std::size_t position() const { return pos_; }

 private:
  const uint8_t* buf_;
  std::size_t length_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

}  // namespace bytes
}  // namespace untangle
