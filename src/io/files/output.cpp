#include "revisit/io/files/output.h"

#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <system_error>

#include "revisit/core/error.h"
#include "revisit/io/files/user_file.h"

namespace revisit::io::files {
namespace fs = std::filesystem;

namespace {

/// What is at `p` without following a last symbolic link: a regular file, nothing, or what
/// else (for messages); `exists` is false only when nothing is there.
struct Entry {
  bool exists = false;
  mode_t mode = 0;
};

Entry entry_at(const fs::path& p) {
  struct stat st {};
  if (::lstat(p.c_str(), &st) != 0) return {};
  return {true, st.st_mode};
}

std::string kind_text(mode_t mode) {
  if (S_ISLNK(mode)) return "a symbolic link";
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

/// The refusal of an output name held by something other than a regular file.
[[noreturn]] void refuse_not_regular(const fs::path& shown, mode_t mode) {
  throw Error(shown.string() + ": is " + kind_text(mode) +
              ", not a regular file; revisit writes its outputs only as regular files and never replaces, "
              "follows or deletes anything else: choose another output name or folder (or remove it "
              "yourself)");
}

/// Writes a whole file, created new (never through an existing name or a link), so that
/// every failure (full disk, quota) is seen: the error of close is the one that reports a
/// failed final flush on some file systems.
bool write_file(const fs::path& path, const std::string& content, int& error) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
  if (fd < 0) {
    error = errno;
    return false;
  }
  bool ok = true;
  for (std::size_t done = 0; ok && done < content.size();) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      error = n < 0 ? errno : ENOSPC;
      ok = false;
    } else {
      done += static_cast<std::size_t>(n);
    }
  }
  if (::close(fd) != 0 && ok) {
    error = errno;
    ok = false;
  }
  return ok;
}

/// The fix for a failed write, by its cause.
std::string write_fix(int error) {
  if (error == ENOSPC || error == EDQUOT) return "free some space on its disk, or choose another folder";
  if (error == ENAMETOOLONG) return "give a shorter name";
  return "check the permissions of the folder, or choose another folder";
}

// ---- clean-up on SIGINT / SIGTERM ----------------------------------------------------------
// A signal handler may only call async-signal-safe functions (unlink, rmdir, write, raise):
// the paths to remove are kept in a fixed table of slots, filled before they are needed and
// never reused, each published by an atomic state, so the handler reads no half-written path.

constexpr int kSlots = 1024;
constexpr std::size_t kPathBytes = 4096;
enum SlotState : int { kFree = 0, kFile = 1, kFolder = 2, kDone = 3 };
struct Slot {
  std::atomic<int> state{kFree};
  char path[kPathBytes];
};
Slot g_slots[kSlots];
std::atomic<int> g_next_slot{0};
std::atomic<bool> g_handlers_installed{false};
// The folders holding outputs already committed by this process (plan's, before plan
// --simulate simulates them): the handler says they were kept.
char g_kept[kPathBytes];
std::atomic<std::size_t> g_kept_bytes{0};

/// Registers a path for the handler to remove; the slot, or −1 when the table is full.
int register_path(const fs::path& p, SlotState kind) {
  const std::string s = p.string();
  if (s.size() + 1 > kPathBytes) return -1;
  const int i = g_next_slot.fetch_add(1);
  if (i >= kSlots) return -1;
  std::memcpy(g_slots[i].path, s.c_str(), s.size() + 1);
  g_slots[i].state.store(kind, std::memory_order_release);
  return i;
}

void unregister_path(int slot) {
  if (slot >= 0) g_slots[slot].state.store(kDone, std::memory_order_release);
}

/// Adds a folder to the handler's list of folders whose committed outputs are kept.
void note_kept(const std::string& folder) {
  const std::size_t used = g_kept_bytes.load();
  const std::string add = (used == 0 ? "" : ", ") + folder;
  if (used + add.size() + 1 > kPathBytes) return;
  if (used > 0 && std::string(g_kept, used).find(folder) != std::string::npos) return;
  std::memcpy(g_kept + used, add.c_str(), add.size());
  g_kept_bytes.store(used + add.size());
}

void say(const char* text, std::size_t bytes) {
  const ssize_t ignored = ::write(STDERR_FILENO, text, bytes);
  (void)ignored;
}

extern "C" void remove_unfinished_outputs(int signal_number) {
  const int used = std::min(g_next_slot.load(), kSlots);
  // Files first, then folders innermost first (they are registered as they are created,
  // outermost first).
  for (int i = 0; i < used; ++i)
    if (g_slots[i].state.load(std::memory_order_acquire) == kFile) ::unlink(g_slots[i].path);
  for (int i = used - 1; i >= 0; --i)
    if (g_slots[i].state.load(std::memory_order_acquire) == kFolder) ::rmdir(g_slots[i].path);
  const char message[] =
      "\nrevisit: interrupted: this run's unfinished outputs (and the earlier outputs they would have "
      "replaced) were removed, and the folders created for them\n";
  say(message, sizeof message - 1);
  if (const std::size_t kept = g_kept_bytes.load(); kept > 0) {
    const char before[] = "revisit: interrupted: outputs completed before the signal were kept in ";
    const char after[] = " (the run did not finish: run it again)\n";
    say(before, sizeof before - 1);
    say(g_kept, kept);
    say(after, sizeof after - 1);
  }
  ::signal(signal_number, SIG_DFL);
  ::raise(signal_number);  // the usual end for the signal: exit status 128 + signal
}

void install_signal_handlers() {
  if (g_handlers_installed.exchange(true)) return;
  struct sigaction action {};
  action.sa_handler = remove_unfinished_outputs;
  sigemptyset(&action.sa_mask);
  sigaddset(&action.sa_mask, SIGINT);
  sigaddset(&action.sa_mask, SIGTERM);
  action.sa_flags = 0;
  for (const int s : {SIGINT, SIGTERM}) {
    struct sigaction previous {};
    // A signal ignored by the parent (nohup, a background job) stays ignored.
    if (::sigaction(s, nullptr, &previous) == 0 && previous.sa_handler == SIG_IGN) continue;
    ::sigaction(s, &action, nullptr);
  }
}

/// Longest file name in the folder `folder` (an existing one), bytes.
std::size_t name_max(const fs::path& folder) {
  const long n = ::pathconf(folder.c_str(), _PC_NAME_MAX);
  return n > 0 ? static_cast<std::size_t>(n) : NAME_MAX;
}

}  // namespace

void OutputDir::check_name(const std::string& name) const {
  if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos ||
      name.find('\0') != std::string::npos)
    throw Error(directory_.string() + ": output file name " + (name.empty() ? "(empty)" : name) +
                " is not a plain file name; give a name without a folder");
  if (name.size() > name_max_)
    throw Error(printable(final_path(name).string(), 120) + ": the file name is " +
                std::to_string(name.size()) + " bytes, more than the " + std::to_string(name_max_) +
                " bytes a name may have in this folder; give a shorter name");
  const Entry e = entry_at(physical_ / name);
  if (e.exists && !S_ISREG(e.mode)) refuse_not_regular(final_path(name), e.mode);
}

OutputDir::OutputDir(const std::string& directory, std::vector<std::string> outputs)
    : directory_(directory), outputs_(std::move(outputs)) {
  install_signal_handlers();
  if (directory.empty()) throw Error("output folder: the name is empty; give a folder name");
  const auto cannot_create = [&](const std::string& reason) {
    remove_created_folders();
    throw Error(directory_.string() + ": cannot create the output folder (" + reason +
                "); choose another folder or fix the permissions");
  };
  // The folder is resolved as the system resolves it (a `..` after a link goes to the link
  // target's parent), so that the folders created are exactly those removed after a failed,
  // stopped or interrupted run: the longest existing prefix is made physical (realpath), and
  // the rest created one folder at a time.
  std::vector<fs::path> parts(directory_.begin(), directory_.end());
  while (!parts.empty() && parts.back().empty()) parts.pop_back();  // "out/" is "out"
  fs::path prefix;
  std::size_t existing = 0;
  for (; existing < parts.size(); ++existing) {
    const fs::path next = prefix / parts[existing];
    struct stat st {};
    if (::lstat(next.c_str(), &st) != 0) break;
    if (S_ISLNK(st.st_mode) && ::stat(next.c_str(), &st) != 0)
      throw Error(directory_.string() + ": cannot create the output folder (" + next.string() +
                  " is a symbolic link to something missing: revisit does not follow it); remove the link "
                  "or choose another folder");
    if (!S_ISDIR(st.st_mode))
      throw Error(directory_.string() + ": cannot create the output folder (" + next.string() + " is " +
                  kind_text(st.st_mode) + ", not a folder); choose another folder");
    prefix = next;
  }
  std::error_code ec;
  fs::path base = prefix.empty() ? fs::current_path(ec) : fs::canonical(prefix, ec);
  if (ec) cannot_create(ec.message());
  for (std::size_t i = existing; i < parts.size(); ++i) {
    const fs::path& part = parts[i];
    if (part == ".") continue;
    if (part == "..") {
      base = base.parent_path();  // physical: base is canonical or a folder we created
      continue;
    }
    base /= part;
    if (part.string().size() > name_max(base.parent_path()))
      cannot_create("the name " + part.string().substr(0, 40) + "… is longer than the file system allows");
    if (::mkdir(base.c_str(), 0777) == 0) {
      created_.push_back(base);
      created_slots_.push_back(register_path(base, kFolder));
      continue;
    }
    const int error = errno;
    const Entry e = entry_at(base);
    if (error == EEXIST && e.exists && S_ISDIR(e.mode)) continue;  // made meanwhile, or after a `..`
    if (error == EEXIST && e.exists) cannot_create(base.string() + " is " + kind_text(e.mode));
    cannot_create(std::strerror(error));
  }
  physical_ = base;
  name_max_ = name_max(physical_);
  // Probe now rather than fail after minutes of computation.
  const fs::path probe = temporary_path();
  int error = 0;
  const bool ok = write_file(probe, "", error);
  ::unlink(probe.c_str());
  if (!ok) {
    remove_created_folders();
    throw Error(directory_.string() + ": cannot write into the output folder (" + std::strerror(error) +
                "); " + write_fix(error));
  }
  // Every output name: short enough, and free or a regular file (a device, a FIFO, a folder or
  // a link there is refused before any work, and never touched).
  try {
    for (const std::string& name : outputs_) check_name(name);
  } catch (const Error&) {
    remove_created_folders();
    throw;
  }
  // Earlier outputs of the command: removed if this run fails or is interrupted.
  for (const std::string& name : outputs_)
    if (entry_at(physical_ / name).exists) stale_slots_.push_back(register_path(physical_ / name, kFile));
}

OutputDir::~OutputDir() {
  for (const Pending& p : pending_) {
    ::unlink(p.temporary.c_str());
    unregister_path(p.slot);
  }
  if (!committed_) {
    remove_stale_outputs(/*keep_written=*/false);
    remove_created_folders();
  }
  for (const int slot : created_slots_) unregister_path(slot);
  for (const int slot : stale_slots_) unregister_path(slot);
}

void OutputDir::remove_created_folders() noexcept {
  // Innermost first; rmdir only removes an empty folder, so nobody's files are lost.
  for (auto it = created_.rbegin(); it != created_.rend(); ++it) ::rmdir(it->c_str());
  created_.clear();
}

void OutputDir::remove_stale_outputs(bool keep_written) noexcept {
  std::string removed;
  for (const std::string& name : outputs_) {
    if (keep_written && std::find(written_.begin(), written_.end(), name) != written_.end()) continue;
    const fs::path p = physical_ / name;
    const Entry e = entry_at(p);  // a regular file only: a link or anything else is never removed
    if (e.exists && S_ISREG(e.mode) && ::unlink(p.c_str()) == 0)
      removed += (removed.empty() ? "" : ", ") + name;
  }
  if (!removed.empty() && !keep_written)
    std::fprintf(stderr,
                 "revisit: removed the outputs of an earlier run from %s (%s): they are not this run's\n",
                 directory_.c_str(), removed.c_str());
}

fs::path OutputDir::temporary_path() {
  // Hidden, short (a legal name of 250 bytes must still have a temporary) and unique per
  // process and call, so concurrent runs never share a temporary.
  return physical_ / (".revisit-" + std::to_string(::getpid()) + "-" + std::to_string(counter_++) + ".tmp");
}

void OutputDir::write(const std::string& name, const std::string& content) {
  check_name(name);
  const fs::path temporary = temporary_path();
  const int slot = register_path(temporary, kFile);
  int error = 0;
  if (!write_file(temporary, content, error)) {
    ::unlink(temporary.c_str());
    unregister_path(slot);
    throw Error(final_path(name).string() + ": cannot write the output file (" + std::strerror(error) +
                "); " + write_fix(error));
  }
  const auto same =
      std::find_if(pending_.begin(), pending_.end(), [&](const Pending& p) { return p.name == name; });
  if (same != pending_.end()) {
    ::unlink(same->temporary.c_str());
    unregister_path(same->slot);
    same->temporary = temporary;
    same->slot = slot;
  } else {
    pending_.push_back(Pending{name, temporary, slot});
  }
}

void OutputDir::commit() {
  // Every name once more, just before: what took its place during the work is not replaced.
  for (const Pending& p : pending_) check_name(p.name);
  while (!pending_.empty()) {
    const Pending& p = pending_.front();
    if (::rename(p.temporary.c_str(), (physical_ / p.name).c_str()) != 0)  // atomic replacement
      throw Error(final_path(p.name).string() + ": cannot move the output file into place (" +
                  std::strerror(errno) + "); check the permissions of the folder");
    unregister_path(p.slot);
    written_.push_back(p.name);
    pending_.erase(pending_.begin());
    committed_ = true;
  }
  committed_ = true;
  note_kept(directory_.string());
  // The folder holds this run's outputs only: earlier ones this run did not write go.
  for (const int slot : stale_slots_) unregister_path(slot);
  stale_slots_.clear();
  remove_stale_outputs(/*keep_written=*/true);
  for (const int slot : created_slots_) unregister_path(slot);
  created_slots_.clear();
}

std::vector<std::string> OutputDir::pending() const {
  std::vector<std::string> names;
  for (const Pending& p : pending_) names.push_back(p.name);
  return names;
}

}  // namespace revisit::io::files
