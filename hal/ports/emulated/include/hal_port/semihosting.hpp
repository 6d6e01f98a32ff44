// ARM semihosting (bkpt 0xAB on M-profile), as QEMU implements it with
// `-semihosting-config enable=on,target=native`. For the image's set-up,
// replay input and log: never call these from the control loop's hot path
// (each call traps into the emulator; on a real board with no debugger
// attached a bkpt faults).
#pragma once

#include <cstddef>
#include <cstdint>

namespace untangle {
namespace semihost {

/// Opens a file for binary reading; -1 on failure.
int32_t open_read(const char* path);
/// Reads up to `length` bytes; returns the number read (0 at end of file, -1 on error).
int32_t read(int32_t handle, uint8_t* buf, std::size_t length);
/// Reads exactly `length` bytes; false at end of file or on error.
bool read_exact(int32_t handle, uint8_t* buf, std::size_t length);
void close(int32_t handle);
/// The command line QEMU passes (-semihosting-config ...,arg=a,arg=b gives "a b").
bool command_line(char* buf, std::size_t capacity);
/// Writes a NUL-terminated string to the host console (no newline added).
void write(const char* text);
/// Ends the emulation with `code` as QEMU's exit status (SYS_EXIT_EXTENDED).
[[noreturn]] void exit(int32_t code);

/// Appends decimal `value` to `buf` at `pos` (NUL-terminated); returns the new pos.
std::size_t append_u32(char* buf, std::size_t capacity, std::size_t pos, uint32_t value);
std::size_t append_i32(char* buf, std::size_t capacity, std::size_t pos, int32_t value);
std::size_t append_hex(char* buf, std::size_t capacity, std::size_t pos, uint32_t value);
std::size_t append_str(char* buf, std::size_t capacity, std::size_t pos, const char* text);

}  // namespace semihost
}  // namespace untangle
