// COBS against the published examples (Cheshire & Baker; the Wikipedia
// table) and against an independent reference encoder written from the
// spec's rules, on random payloads.
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

#include "hal/link/cobs.hpp"

#include <CppUTest/TestHarness.h>

using namespace untangle::link;

namespace {

using Bytes = std::vector<uint8_t>;

// The spec's rules, applied literally: split the input at each zero; each
// piece becomes blocks of at most 254 bytes, every block prefixed by
// (length + 1); a block of 254 (code 0xFF) carries no implied zero, so a
// piece that is an exact multiple of 254 long needs a trailing empty block
// (code 0x01) to carry its zero -- except at the very end, where no zero follows.
Bytes reference_encode(const Bytes& in) {
  std::vector<Bytes> pieces(1);
  for (uint8_t b : in) {
    if (b == 0) pieces.emplace_back();
    else pieces.back().push_back(b);
  }
  Bytes out;
  for (std::size_t p = 0; p < pieces.size(); ++p) {
    const Bytes& piece = pieces[p];
    const bool last = (p + 1 == pieces.size());
    std::size_t i = 0;
    bool ended_on_full_block = false;
    while (piece.size() - i >= 254) {
      out.push_back(0xFF);
      out.insert(out.end(), piece.begin() + static_cast<long>(i), piece.begin() + static_cast<long>(i + 254));
      i += 254;
      ended_on_full_block = true;
    }
    const std::size_t rest = piece.size() - i;
    if (rest == 0 && ended_on_full_block && last) continue;
    out.push_back(static_cast<uint8_t>(rest + 1));
    out.insert(out.end(), piece.begin() + static_cast<long>(i), piece.end());
  }
  return out;
}

Bytes encode(const Bytes& in) {
  Bytes out(cobs_max_encoded_size(in.size()));
  const CobsResult r = cobs_encode(in.data(), in.size(), out.data(), out.size());
  CHECK(r.status == CobsStatus::kOk);
  out.resize(r.length);
  return out;
}

Bytes decode(const Bytes& in, CobsStatus expected = CobsStatus::kOk) {
  Bytes out(in.size() + 1);
  const CobsResult r = cobs_decode(in.data(), in.size(), out.data(), out.size());
  CHECK(r.status == expected);
  out.resize(r.length);
  return out;
}

Bytes range_bytes(int first, int last) {
  Bytes v;
  for (int b = first; b <= last; ++b) v.push_back(static_cast<uint8_t>(b));
  return v;
}

Bytes concat(Bytes a, const Bytes& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

void check_round_trip(const Bytes& in) {
  const Bytes enc = encode(in);
  for (uint8_t b : enc) CHECK(b != 0);
  CHECK(enc == reference_encode(in));
  CHECK(enc.size() <= cobs_max_encoded_size(in.size()));
  CHECK(decode(enc) == in);
}

}  // namespace

TEST_GROUP(Cobs){};

TEST(Cobs, PublishedExamples) {
  CHECK(encode(Bytes{}) == (Bytes{0x01}));
  CHECK(encode(Bytes{0x00}) == (Bytes{0x01, 0x01}));
  CHECK(encode(Bytes{0x00, 0x00}) == (Bytes{0x01, 0x01, 0x01}));
  CHECK(encode(Bytes{0x00, 0x11, 0x00}) == (Bytes{0x01, 0x02, 0x11, 0x01}));
  CHECK(encode(Bytes{0x11, 0x22, 0x00, 0x33}) == (Bytes{0x03, 0x11, 0x22, 0x02, 0x33}));
  CHECK(encode(Bytes{0x11, 0x22, 0x33, 0x44}) == (Bytes{0x05, 0x11, 0x22, 0x33, 0x44}));
  CHECK(encode(Bytes{0x11, 0x00, 0x00, 0x00}) == (Bytes{0x02, 0x11, 0x01, 0x01, 0x01}));
  // 254 non-zero bytes: one full block, no trailing code.
  CHECK(encode(range_bytes(0x01, 0xFE)) == concat(Bytes{0xFF}, range_bytes(0x01, 0xFE)));
  // A zero then 254 non-zero bytes.
  CHECK(encode(concat(Bytes{0x00}, range_bytes(0x01, 0xFE))) == concat(Bytes{0x01, 0xFF}, range_bytes(0x01, 0xFE)));
  // 255 non-zero bytes: a full block, then a block of one.
  CHECK(encode(range_bytes(0x01, 0xFF)) == concat(concat(Bytes{0xFF}, range_bytes(0x01, 0xFE)), Bytes{0x02, 0xFF}));
  // 254 non-zero bytes then a zero: the zero needs its own empty block.
  CHECK(encode(concat(range_bytes(0x02, 0xFF), Bytes{0x00})) ==
        concat(concat(Bytes{0xFF}, range_bytes(0x02, 0xFF)), Bytes{0x01, 0x01}));
  CHECK(encode(concat(range_bytes(0x03, 0xFF), Bytes{0x00, 0x01})) ==
        concat(concat(Bytes{0xFE}, range_bytes(0x03, 0xFF)), Bytes{0x02, 0x01}));
}

TEST(Cobs, DecodesPublishedExamples) {
  CHECK(decode(Bytes{0x01}) == Bytes{});
  CHECK(decode(Bytes{0x01, 0x01}) == (Bytes{0x00}));
  CHECK(decode(Bytes{0x03, 0x11, 0x22, 0x02, 0x33}) == (Bytes{0x11, 0x22, 0x00, 0x33}));
  CHECK(decode(concat(Bytes{0xFF}, range_bytes(0x01, 0xFE))) == range_bytes(0x01, 0xFE));
}

TEST(Cobs, AllZeroPayloadsRoundTrip) {
  for (std::size_t n = 0; n <= 300; ++n) check_round_trip(Bytes(n, 0x00));
  CHECK(encode(Bytes(3, 0x00)) == (Bytes{0x01, 0x01, 0x01, 0x01}));
}

TEST(Cobs, RunsOf254And255NonZeroBytesRoundTrip) {
  for (std::size_t n : {253u, 254u, 255u, 256u, 508u, 509u, 600u}) {
    check_round_trip(Bytes(n, 0x5A));
    check_round_trip(concat(Bytes(n, 0x5A), Bytes{0x00}));
    check_round_trip(concat(Bytes{0x00}, Bytes(n, 0x5A)));
  }
  // Zero-free runs cost one code byte per 254 bytes; the bound is tight at 255.
  CHECK(encode(Bytes(254, 0x5A)).size() == 255u);
  CHECK(encode(Bytes(508, 0x5A)).size() == 510u);
  CHECK(encode(Bytes(255, 0x5A)).size() == cobs_max_encoded_size(255));
}

TEST(Cobs, RandomPayloadsRoundTripAgainstReference) {
  std::mt19937 rng(20240611);
  std::uniform_int_distribution<int> length(0, 700);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<int> percent(0, 99);
  for (int trial = 0; trial < 400; ++trial) {
    // Zero density from none to mostly zeros, so long runs and dense zeros both occur.
    const int zero_percent = (trial % 5) * 20;
    Bytes v(static_cast<std::size_t>(length(rng)));
    for (auto& b : v) b = percent(rng) < zero_percent ? 0 : static_cast<uint8_t>(1 + byte(rng) % 255);
    check_round_trip(v);
  }
}

TEST(Cobs, EncodeNeverWritesPastCapacity) {
  const Bytes in(300, 0x77);
  const std::size_t bound = cobs_max_encoded_size(in.size());
  for (std::size_t cap = 0; cap < bound; ++cap) {
    Bytes out(bound + 8, 0xAA);
    const CobsResult r = cobs_encode(in.data(), in.size(), out.data(), cap);
    CHECK(r.status == CobsStatus::kOutputTooSmall);
    LONGS_EQUAL(0, r.length);
    for (std::size_t i = cap; i < out.size(); ++i) LONGS_EQUAL(0xAA, out[i]);
  }
  Bytes out(bound, 0xAA);
  CHECK(cobs_encode(in.data(), in.size(), out.data(), bound).status == CobsStatus::kOk);
}

TEST(Cobs, DecodeNeverWritesPastCapacity) {
  const Bytes raw = concat(Bytes(100, 0x33), Bytes{0x00, 0x44});
  const Bytes enc = encode(raw);
  for (std::size_t cap = 0; cap < raw.size(); ++cap) {
    Bytes out(raw.size() + 8, 0xAA);
    const CobsResult r = cobs_decode(enc.data(), enc.size(), out.data(), cap);
    CHECK(r.status == CobsStatus::kOutputTooSmall);
    for (std::size_t i = cap; i < out.size(); ++i) LONGS_EQUAL(0xAA, out[i]);
  }
}

TEST(Cobs, CorruptFramesRejected) {
  // A zero inside a frame can only be a lost delimiter.
  decode(Bytes{0x03, 0x11, 0x00, 0x02, 0x33}, CobsStatus::kZeroInInput);
  decode(Bytes{0x00}, CobsStatus::kZeroInInput);
  // A code byte that promises more bytes than the frame holds.
  decode(Bytes{0x05, 0x11, 0x22}, CobsStatus::kCodeOverrun);
  decode(Bytes{0x02, 0x11, 0x09}, CobsStatus::kCodeOverrun);
  decode(Bytes{}, CobsStatus::kEmptyInput);
  // Truncating any valid multi-block encoding is caught.
  const Bytes enc = encode(concat(Bytes(300, 0x42), Bytes{0x00, 0x01, 0x02}));
  for (std::size_t cut = 1; cut < enc.size(); ++cut) {
    Bytes out(enc.size());
    const CobsResult r = cobs_decode(enc.data(), enc.size() - cut, out.data(), out.size());
    const bool rejected_or_different =
        r.status != CobsStatus::kOk || Bytes(out.begin(), out.begin() + static_cast<long>(r.length)) != decode(enc);
    CHECK(rejected_or_different);
  }
}
