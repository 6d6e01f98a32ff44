// Host-only replay file writer (sim_host run --record, and the generator of
// tests/firmware). Writes to "<path>.partial" and renames it to <path> in
// close(), so a crashed or abandoned run never leaves a half-written replay
// under the final name. Format: firmware/REPLAY_FORMAT.md.
//
//   untangle::replay::ReplayWriter w;
//   if (!w.open("trial0.replay", untangle::replay::make_header(cfg, 1000))) ...
//   per board call:  w.append(input, recorded_output);
//   w.close();  // patches tick_count into the header, then renames
#pragma once

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

#include "firmware/replay.hpp"

namespace untangle {
namespace replay {

class ReplayWriter {
 public:
  ReplayWriter() = default;
  ReplayWriter(const ReplayWriter&) = delete;
  ReplayWriter& operator=(const ReplayWriter&) = delete;
  /// An open writer that was never closed removes its temporary file.
  ~ReplayWriter();

  /// Starts a file. False (with error() set) if the header is invalid or the
  /// temporary file cannot be created.
  bool open(const std::string& path, const ReplayHeader& header);

  /// One call of the board's tick. The shape must match the header's legs and dof.
  template <int NLegs, int Dof>
  bool append(const BoardTickInput<NLegs, Dof>& in, const RecordedOutput<NLegs, Dof>& out) {
    if (NLegs != header_.legs || Dof != header_.dof) return fail("tick shape differs from the header");
    uint8_t buf[kMaxRecordSize];
    std::size_t n = 0;
    const ReplayStatus s = encode_tick(in, out, buf, sizeof buf, n);
    if (s != ReplayStatus::kOk) return fail(std::string("encode_tick: ") + to_string(s));
    return write_record(buf, n);
  }

  /// Finishes the file: tick count into the header, flush, rename. False if
  /// anything failed since open() (the temporary file is then removed).
  bool close();
  /// Abandons the file: the temporary is removed, nothing appears at path.
  void abandon();

  bool is_open() const { return file_.is_open(); }
  uint32_t ticks_written() const { return header_.tick_count; }
  const std::string& error() const { return error_; }

 private:
  bool write_record(const uint8_t* bytes, std::size_t n);
  bool fail(const std::string& why);

  std::ofstream file_;
  std::string path_;
  std::string temp_path_;
  ReplayHeader header_{};
  std::string error_;
  bool failed_ = false;
};

}  // namespace replay
}  // namespace untangle
