// revisit::io::files user files — the one way every reader (map, plan.json, paving, CSV, GeoJSON
// areas, ENC cells) opens a file the user named: regular files only (a FIFO, a device such as
// /dev/zero, /proc/self/mem or a folder is refused at once, never read), at most a stated
// size (refused before reading), read whole. Every refusal is a revisit::Error naming the
// file, what is wrong and the fix (exit 2). Part of revisit_core: no CGAL, no JSON.
#pragma once

#include <cstddef>
#include <string>

namespace revisit::io::files {

/// Size limits of the user files (bytes), stated in the README ("Formats").
constexpr std::size_t kMaxMapBytes = 64u << 20;       ///< map .json, import-csv's CSV and GeoJSON areas
constexpr std::size_t kMaxPlanBytes = 256u << 20;     ///< plan.json (departure sets can be large)
constexpr std::size_t kMaxPavingBytes = 1024u << 20;  ///< paving files of `revisit pave`
constexpr std::size_t kMaxChartBytes = 256u << 20;    ///< S-57 ENC cells (.000)

/// Throws revisit::Error unless `path` names a regular file of at most `max_bytes` bytes that
/// can be opened for reading. `what` names the kind of file in messages ("map file").
void check_user_file(const std::string& path, const std::string& what, std::size_t max_bytes);

/// The whole content of the regular file `path` (see check_user_file); refuses it as soon as
/// it proves larger than `max_bytes` (also for files whose size stat() does not tell).
std::string read_user_file(const std::string& path, const std::string& what, std::size_t max_bytes);

/// The byte offset of the first invalid UTF-8 sequence in `text` (overlong forms, surrogates
/// and code points above U+10FFFF are invalid), or std::string::npos if it is all valid.
std::size_t invalid_utf8_at(const std::string& text);

/// Longest id (landmark, target, obstacle) in a map, a plan or an imported file, in bytes:
/// ids name layers, table rows and messages.
constexpr std::size_t kMaxIdBytes = 200;

/// Why a number of a JSON text is refused, and where it starts.
struct BadNumber {
  enum Kind { None, Overflow, Underflow, Subnormal } kind = None;
  std::size_t offset = 0;  ///< byte offset of the number's first character
  std::string token;       ///< the number as written
};

/// The first number of the JSON `text` (outside strings) that overflows a double (1e999),
/// underflows to 0 although it is not 0 (1e-400), or is subnormal (below 2.2e-308 in
/// magnitude, such as 5e-324: a value no length, angle or speed can meaningfully have).
BadNumber first_bad_json_number(const std::string& text);

/// What is wrong with it and the fix, for a message ("the number 1e-400 underflows …; write …").
std::string bad_number_message(const BadNumber& b);

/// "line L, column C" (1-based; the column counts bytes) of byte `offset` in `text`.
std::string line_column(const std::string& text, std::size_t offset);

/// `s` for a message: control characters escaped (\n, \t, \x00 …), at most `max_chars`
/// characters of it followed by "… (N bytes)" when longer, so that a 1 MB or multi-line value
/// never floods or breaks a message.
std::string printable(const std::string& s, std::size_t max_chars = 40);

/// Human size, e.g. "64 MiB".
std::string size_text(std::size_t bytes);

}  // namespace revisit::io::files
