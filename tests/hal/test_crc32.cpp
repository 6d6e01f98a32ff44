// CRC-32/ISO-HDLC against its catalogued check value and an independent
// bit-at-a-time reference.
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

#include "hal/link/crc32.hpp"

#include <CppUTest/TestHarness.h>

using untangle::link::Crc32;
using untangle::link::crc32;

namespace {

// The textbook definition, one bit per step, written independently of the
// nibble table: reflected input and output, poly 0x04C11DB7 reflected.
uint32_t crc32_bitwise_reference(const std::vector<uint8_t>& data) {
  uint32_t r = 0xFFFFFFFFu;
  for (uint8_t b : data) {
    r ^= b;
    for (int k = 0; k < 8; ++k) r = (r & 1u) ? (r >> 1) ^ 0xEDB88320u : (r >> 1);
  }
  return ~r;
}

std::vector<uint8_t> random_bytes(std::mt19937& rng, std::size_t n) {
  std::uniform_int_distribution<int> byte(0, 255);
  std::vector<uint8_t> v(n);
  for (auto& b : v) b = static_cast<uint8_t>(byte(rng));
  return v;
}

}  // namespace

TEST_GROUP(Crc32){};

TEST(Crc32, CheckValueOf123456789) {
  const uint8_t text[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  UNSIGNED_LONGS_EQUAL(0xCBF43926u, crc32(text, sizeof text));
  UNSIGNED_LONGS_EQUAL(Crc32::kCheckValue, crc32(text, sizeof text));
}

TEST(Crc32, EmptyInputIsZero) {
  UNSIGNED_LONGS_EQUAL(0x00000000u, crc32(nullptr, 0));
  Crc32 c;
  UNSIGNED_LONGS_EQUAL(0x00000000u, c.value());
}

TEST(Crc32, KnownVectors) {
  // Single bytes and a run of zeros, from the catalogue's definition (zlib crc32).
  const uint8_t a[] = {'a'};
  UNSIGNED_LONGS_EQUAL(0xE8B7BE43u, crc32(a, 1));
  const uint8_t zeros[4] = {0, 0, 0, 0};
  UNSIGNED_LONGS_EQUAL(0x2144DF1Cu, crc32(zeros, 4));
}

TEST(Crc32, MatchesBitwiseReferenceOnRandomData) {
  std::mt19937 rng(1234);
  for (std::size_t n = 0; n < 300; n += 7) {
    const std::vector<uint8_t> v = random_bytes(rng, n);
    UNSIGNED_LONGS_EQUAL(crc32_bitwise_reference(v), crc32(v.data(), v.size()));
  }
}

TEST(Crc32, IncrementalEqualsOneShotAtEverySplit) {
  std::mt19937 rng(99);
  const std::vector<uint8_t> v = random_bytes(rng, 123);
  const uint32_t one_shot = crc32(v.data(), v.size());
  for (std::size_t split = 0; split <= v.size(); ++split) {
    Crc32 c;
    c.update(v.data(), split);
    c.update(v.data() + split, v.size() - split);
    UNSIGNED_LONGS_EQUAL(one_shot, c.value());
  }
  Crc32 bytewise;
  for (uint8_t b : v) bytewise.update_byte(b);
  UNSIGNED_LONGS_EQUAL(one_shot, bytewise.value());
}

TEST(Crc32, ResetStartsOver) {
  const uint8_t text[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  Crc32 c;
  c.update(text, 4);
  c.reset();
  c.update(text, sizeof text);
  UNSIGNED_LONGS_EQUAL(0xCBF43926u, c.value());
}

TEST(Crc32, DetectsEverySingleBitFlip) {
  std::mt19937 rng(7);
  std::vector<uint8_t> v = random_bytes(rng, 64);
  const uint32_t good = crc32(v.data(), v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      v[i] = static_cast<uint8_t>(v[i] ^ (1u << bit));
      CHECK(crc32(v.data(), v.size()) != good);
      v[i] = static_cast<uint8_t>(v[i] ^ (1u << bit));
    }
  }
}
