#include "replay_writer.hpp"

#include <cstdio>

namespace untangle {
namespace replay {

ReplayWriter::~ReplayWriter() {
  if (is_open()) abandon();
}

bool ReplayWriter::fail(const std::string& why) {
  if (!failed_) error_ = why;
  failed_ = true;
  return false;
}

bool ReplayWriter::open(const std::string& path, const ReplayHeader& header) {
  if (is_open()) abandon();
  failed_ = false;
  error_.clear();
  header_ = header;
  header_.tick_count = 0;
  uint8_t buf[kMaxHeaderSize];
  std::size_t n = 0;
  const ReplayStatus s = encode_header(header_, buf, sizeof buf, n);
  if (s != ReplayStatus::kOk) return fail(std::string("encode_header: ") + to_string(s));
  path_ = path;
  temp_path_ = path + ".partial";
  file_.open(temp_path_, std::ios::binary | std::ios::trunc);
  if (!file_) return fail("cannot create " + temp_path_);
  file_.write(reinterpret_cast<const char*>(buf), static_cast<std::streamsize>(n));
  if (!file_) return fail("cannot write " + temp_path_);
  return true;
}

bool ReplayWriter::write_record(const uint8_t* bytes, std::size_t n) {
  if (!is_open()) return fail("append without open");
  if (failed_) return false;
  if (header_.tick_count == 0xFFFFFFFFu) return fail("too many ticks for one file");
  file_.write(reinterpret_cast<const char*>(bytes), static_cast<std::streamsize>(n));
  if (!file_) return fail("cannot write " + temp_path_);
  ++header_.tick_count;
  return true;
}

bool ReplayWriter::close() {
  if (!is_open()) return fail("close without open");
  if (!failed_) {
    uint8_t buf[kMaxHeaderSize];
    std::size_t n = 0;
    const ReplayStatus s = encode_header(header_, buf, sizeof buf, n);
    if (s != ReplayStatus::kOk) fail(std::string("encode_header: ") + to_string(s));
    file_.seekp(0);
    file_.write(reinterpret_cast<const char*>(buf), static_cast<std::streamsize>(n));
    file_.flush();
    if (!file_) fail("cannot finish " + temp_path_);
  }
  file_.close();
  if (failed_) {
    std::remove(temp_path_.c_str());
    return false;
  }
  if (std::rename(temp_path_.c_str(), path_.c_str()) != 0) {
    std::remove(temp_path_.c_str());
    return fail("cannot rename " + temp_path_ + " to " + path_);
  }
  return true;
}

void ReplayWriter::abandon() {
  if (file_.is_open()) file_.close();
  if (!temp_path_.empty()) std::remove(temp_path_.c_str());
}

}  // namespace replay
}  // namespace untangle
