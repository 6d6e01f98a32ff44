#include "hal/link/cobs.hpp"

namespace untangle {
namespace link {
namespace {

// A code byte c says: c - 1 data bytes follow, then (unless c == 0xFF, or the
// frame ends) an implied zero. 0xFF marks a full block of 254 non-zero bytes.
constexpr uint8_t kFullBlockCode = 0xFFu;
constexpr std::size_t kMaxBlockData = 254u;

CobsResult fail(CobsStatus s) { return CobsResult{s, 0u}; }

}  // namespace

CobsResult cobs_encode(const uint8_t* in, std::size_t in_length, uint8_t* out, std::size_t out_capacity) {
  if (out == nullptr || (in == nullptr && in_length != 0u)) return fail(CobsStatus::kOutputTooSmall);
  // Checking the worst case up front keeps the loop free of per-byte capacity
  // tests and guarantees a partial frame is never left looking complete.
  if (out_capacity < cobs_max_encoded_size(in_length)) return fail(CobsStatus::kOutputTooSmall);

  std::size_t code_pos = 0;  // where the current block's code byte goes
  std::size_t write = 1;     // next data byte position
  uint8_t code = 1;          // 1 + data bytes in the current block
  for (std::size_t i = 0; i < in_length; ++i) {
    if (in[i] == 0u) {
      out[code_pos] = code;
      code_pos = write++;
      code = 1;
      continue;
    }
    out[write++] = in[i];
    ++code;
    // A full block ends without an implied zero. Only open a new block if more
    // input follows: a trailing full block needs no empty block after it.
    if (code == kFullBlockCode && i + 1u < in_length) {
      out[code_pos] = code;
      code_pos = write++;
      code = 1;
    }
  }
  out[code_pos] = code;
  return CobsResult{CobsStatus::kOk, write};
}

CobsResult cobs_decode(const uint8_t* in, std::size_t in_length, uint8_t* out, std::size_t out_capacity) {
  if (in == nullptr || in_length == 0u) return fail(CobsStatus::kEmptyInput);
  if (out == nullptr) return fail(CobsStatus::kOutputTooSmall);

  std::size_t read = 0;
  std::size_t write = 0;
  while (read < in_length) {  // each pass consumes at least the code byte
    const uint8_t code = in[read++];
    if (code == 0u) return fail(CobsStatus::kZeroInInput);
    const std::size_t data_bytes = static_cast<std::size_t>(code) - 1u;
    if (data_bytes > in_length - read) return fail(CobsStatus::kCodeOverrun);
    if (data_bytes > out_capacity - write) return fail(CobsStatus::kOutputTooSmall);
    for (std::size_t k = 0; k < data_bytes; ++k) {
      const uint8_t b = in[read++];
      if (b == 0u) return fail(CobsStatus::kZeroInInput);
      out[write++] = b;
    }
    const bool frame_ends = (read == in_length);
    if (code != kFullBlockCode && !frame_ends) {
      if (write >= out_capacity) return fail(CobsStatus::kOutputTooSmall);
      out[write++] = 0u;
    }
  }
  static_assert(kMaxBlockData == static_cast<std::size_t>(kFullBlockCode) - 1u, "block size and code agree");
  return CobsResult{CobsStatus::kOk, write};
}

}  // namespace link
}  // namespace untangle
