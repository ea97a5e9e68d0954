#include "revisit/io/files/user_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/vfs.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "revisit/core/error.h"

namespace revisit::io::files {
namespace {

/// Closes the descriptor on every path out.
struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

std::string kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "is a directory";
  if (S_ISFIFO(mode)) return "is a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "is a character device (such as /dev/zero)";
  if (S_ISBLK(mode)) return "is a block device";
  if (S_ISSOCK(mode)) return "is a socket";
  return "is not a regular file";
}

[[noreturn]] void refuse_kind(const std::string& path, const std::string& what, mode_t mode) {
  if (S_ISDIR(mode))
    throw Error(path + ": is a directory, not a " + what + "; give the path of the " + what + " inside it");
  throw Error(path + ": " + kind_of(mode) + ", not a regular file; revisit reads a " + what +
              " only from a regular file (never from a pipe or a device): save it to a file and give that");
}

[[noreturn]] void refuse_size(const std::string& path, const std::string& what, std::size_t max_bytes,
                              const std::string& size) {
  throw Error(path + ": the " + what + " is " + size + ", more than the " + size_text(max_bytes) +
              " limit for a " + what + "; give a smaller file (split the area, or coarsen it)");
}

/// Opens `path` read-only without blocking (a FIFO without a writer would block open(2)) and
/// checks that it is a regular file within the size limit.
int open_checked(const std::string& path, const std::string& what, std::size_t max_bytes) {
  struct stat st {};
  // stat first: a FIFO or a device is refused without even opening it.
  if (::stat(path.c_str(), &st) != 0)
    throw Error(path + ": cannot open the " + what + " (" + std::strerror(errno) +
                "); check the path and the permissions");
  if (!S_ISREG(st.st_mode)) refuse_kind(path, what, st.st_mode);
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0)
    throw Error(path + ": cannot open the " + what + " (" + std::strerror(errno) +
                "); check the path and the permissions");
  // Again on what was opened: the path may have been swapped in between.
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    refuse_kind(path, what, st.st_mode);
  }
  // /proc/self/mem, /sys files: regular in stat() but no file on a disk (reads fail, or never
  // end, or show the process's memory).
  struct statfs fs {};
  constexpr long kProcMagic = 0x9fa0, kSysfsMagic = 0x62656572, kDebugfsMagic = 0x64626720;
  if (::fstatfs(fd, &fs) == 0 &&
      (static_cast<long>(fs.f_type) == kProcMagic || static_cast<long>(fs.f_type) == kSysfsMagic ||
       static_cast<long>(fs.f_type) == kDebugfsMagic)) {
    ::close(fd);
    throw Error(path + ": is a file of the kernel (/proc or /sys), not a regular file; revisit reads a " +
                what + " only from a regular file on a disk: save it to a file and give that");
  }
  if (static_cast<unsigned long long>(st.st_size) > max_bytes) {
    ::close(fd);
    refuse_size(path, what, max_bytes, size_text(static_cast<std::size_t>(st.st_size)));
  }
  return fd;
}

}  // namespace

std::string size_text(std::size_t bytes) {
  char buf[64];
  if (bytes >= (1u << 20) && bytes % (1u << 20) == 0)
    std::snprintf(buf, sizeof buf, "%zu MiB", bytes >> 20);
  else if (bytes >= (1u << 20))
    std::snprintf(buf, sizeof buf, "%.1f MiB", static_cast<double>(bytes) / (1u << 20));
  else
    std::snprintf(buf, sizeof buf, "%zu bytes", bytes);
  return buf;
}

void check_user_file(const std::string& path, const std::string& what, std::size_t max_bytes) {
  Fd fd{open_checked(path, what, max_bytes)};
}

std::string read_user_file(const std::string& path, const std::string& what, std::size_t max_bytes) {
  Fd fd{open_checked(path, what, max_bytes)};
  std::string text;
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd.fd, buf, sizeof buf);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      throw Error(path + ": cannot read the " + what + " (" + std::strerror(errno) +
                  "); give a regular file on a readable disk");
    }
    // Some files (in /proc, say) have no size in stat(): the limit holds while reading too.
    if (text.size() + static_cast<std::size_t>(n) > max_bytes) refuse_size(path, what, max_bytes, "larger");
    text.append(buf, static_cast<std::size_t>(n));
  }
  return text;
}

std::size_t invalid_utf8_at(const std::string& text) {
  const auto* s = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n;) {
    const unsigned char c = s[i];
    if (c < 0x80) {
      ++i;
      continue;
    }
    std::size_t len = 0;
    unsigned lo = 0x80, hi = 0xBF;  // the allowed range of the second byte
    if (c >= 0xC2 && c <= 0xDF)
      len = 2;
    else if (c == 0xE0)
      len = 3, lo = 0xA0;
    else if (c == 0xED)
      len = 3, hi = 0x9F;  // no UTF-16 surrogates
    else if (c >= 0xE1 && c <= 0xEF)
      len = 3;
    else if (c == 0xF0)
      len = 4, lo = 0x90;
    else if (c >= 0xF1 && c <= 0xF3)
      len = 4;
    else if (c == 0xF4)
      len = 4, hi = 0x8F;  // at most U+10FFFF
    else
      return i;
    if (i + len > n) return i;
    if (s[i + 1] < lo || s[i + 1] > hi) return i;
    for (std::size_t k = 2; k < len; ++k)
      if (s[i + k] < 0x80 || s[i + k] > 0xBF) return i;
    i += len;
  }
  return std::string::npos;
}

BadNumber first_bad_json_number(const std::string& text) {
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n;) {
    const char c = text[i];
    if (c == '"') {  // skip the string, escapes included
      for (++i; i < n && text[i] != '"'; ++i)
        if (text[i] == '\\') ++i;
      ++i;
      continue;
    }
    if (c != '-' && (c < '0' || c > '9')) {
      ++i;
      continue;
    }
    std::size_t j = i;
    bool nonzero_mantissa = false, exponent = false;
    for (; j < n; ++j) {
      const char d = text[j];
      if (d == 'e' || d == 'E')
        exponent = true;
      else if (d >= '1' && d <= '9')
        nonzero_mantissa = nonzero_mantissa || !exponent;
      else if (d != '0' && d != '.' && d != '-' && d != '+')
        break;
    }
    BadNumber b;
    b.offset = i;
    b.token = text.substr(i, j - i);
    errno = 0;
    const double v = std::strtod(b.token.c_str(), nullptr);
    if (std::isinf(v))
      b.kind = BadNumber::Overflow;
    else if (v == 0 && nonzero_mantissa)
      b.kind = BadNumber::Underflow;
    else if (v != 0 && std::fabs(v) < DBL_MIN)
      b.kind = BadNumber::Subnormal;
    if (b.kind != BadNumber::None) return b;
    i = j;
  }
  return {};
}

std::string bad_number_message(const BadNumber& b) {
  const std::string number = "the number " + printable(b.token, 30);
  switch (b.kind) {
    case BadNumber::Overflow:
      return number +
             " is not finite (it overflows a double: JSON has no NaN or infinity); write a finite number";
    case BadNumber::Underflow:
      return number +
             " underflows to 0 (it is below the smallest double, about 4.9e-324); write 0 if 0 is "
             "meant, else a number of ordinary size";
    case BadNumber::Subnormal:
      return number +
             " is subnormal (smaller than 2.2e-308 in magnitude: no length, angle or speed is "
             "meaningful at that size); write 0 if 0 is meant, else a number of ordinary size";
    default:
      return number + " is fine";
  }
}

std::string line_column(const std::string& text, std::size_t offset) {
  offset = std::min(offset, text.size());
  const std::size_t line = 1 + static_cast<std::size_t>(std::count(
                                   text.begin(), text.begin() + static_cast<std::ptrdiff_t>(offset), '\n'));
  const std::size_t start = offset == 0 ? std::string::npos : text.rfind('\n', offset - 1);
  const std::size_t column = start == std::string::npos ? offset + 1 : offset - start;
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

std::string printable(const std::string& s, std::size_t max_chars) {
  std::string out;
  std::size_t shown = 0, i = 0;
  for (; i < s.size() && shown < max_chars; ++shown) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x20 || c == 0x7F) {
      char buf[8];
      if (c == '\n')
        out += "\\n";
      else if (c == '\t')
        out += "\\t";
      else if (c == '\r')
        out += "\\r";
      else
        std::snprintf(buf, sizeof buf, "\\x%02X", c), out += buf;
      ++i;
      continue;
    }
    // One whole UTF-8 character (never cut one in two); an invalid byte is shown as \xNN.
    std::size_t len = c < 0x80 ? 1 : c >= 0xF0 ? 4 : c >= 0xE0 ? 3 : c >= 0xC0 ? 2 : 0;
    const std::string one = len == 0 || i + len > s.size() ? std::string() : s.substr(i, len);
    if (one.empty() || invalid_utf8_at(one) != std::string::npos) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02X", c);
      out += buf;
      ++i;
      continue;
    }
    out += one;
    i += len;
  }
  if (i < s.size()) out += "… (" + std::to_string(s.size()) + " bytes)";
  return out;
}

}  // namespace revisit::io::files
