// Files that appear whole or not at all: written under a temporary name in the
// same directory (so the rename cannot cross file systems), renamed into place
// by commit(). Destroyed without commit() (an error on the way), the temporary
// is removed and the final name is untouched.
#pragma once

#include <cstdio>
#include <stdexcept>
#include <string>
#include <string_view>

namespace sim_runner {

/// An I/O failure; the message names the file.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class AtomicFile {
 public:
  explicit AtomicFile(std::string final_path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void write(std::string_view bytes);
  void commit();
  const std::string& temp_path() const { return temp_path_; }

 private:
  std::string final_path_;
  std::string temp_path_;
  std::FILE* file_ = nullptr;
  bool committed_ = false;
};

/// The whole file at once.
void write_file_atomically(const std::string& path, std::string_view bytes);

/// Creates `dir` and its missing parents (like mkdir -p); OutputError on failure.
void make_directories(const std::string& dir);

}  // namespace sim_runner
