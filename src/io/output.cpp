#include "revisit/io/output.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <system_error>

#include "revisit/core/error.h"

namespace revisit::io {
namespace fs = std::filesystem;

namespace {

/// Writes a whole file with C stdio so that every failure (full disk, quota) is seen: the
/// error of fclose is the one that reports a failed final flush.
bool write_file(const fs::path& path, const std::string& content, std::string& reason) {
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) {
    reason = std::strerror(errno);
    return false;
  }
  const std::size_t written = std::fwrite(content.data(), 1, content.size(), file);
  const bool write_ok = written == content.size() && std::fflush(file) == 0;
  if (!write_ok) reason = std::strerror(errno);
  const bool close_ok = std::fclose(file) == 0;
  if (write_ok && !close_ok) reason = std::strerror(errno);
  return write_ok && close_ok;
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

extern "C" void remove_unfinished_outputs(int signal_number) {
  const int used = std::min(g_next_slot.load(), kSlots);
  // Files first, then folders in registration order (innermost first).
  for (int i = 0; i < used; ++i)
    if (g_slots[i].state.load(std::memory_order_acquire) == kFile) ::unlink(g_slots[i].path);
  for (int i = 0; i < used; ++i)
    if (g_slots[i].state.load(std::memory_order_acquire) == kFolder) ::rmdir(g_slots[i].path);
  const char message[] =
      "\nrevisit: interrupted: this run's unfinished outputs (and the earlier outputs they would have "
      "replaced) were removed, and the folders it created\n";
  const ssize_t ignored = ::write(STDERR_FILENO, message, sizeof message - 1);
  (void)ignored;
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

}  // namespace

OutputDir::OutputDir(const std::string& directory, std::vector<std::string> outputs)
    : directory_(directory), outputs_(std::move(outputs)) {
  install_signal_handlers();
  if (directory.empty()) throw Error("output folder: the name is empty; give a folder name");
  // Remember which folders do not exist yet, so that an uncommitted run can remove them.
  std::error_code ec;
  fs::path absolute = fs::absolute(directory_, ec).lexically_normal();
  if (!absolute.has_filename()) absolute = absolute.parent_path();  // "out/" is "out"
  for (fs::path p = absolute; !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
    created_.insert(created_.begin(), p);
    if (p == p.parent_path()) break;
  }
  // Innermost first, so that the signal handler's rmdir goes from the inside out.
  for (auto it = created_.rbegin(); it != created_.rend(); ++it)
    created_slots_.push_back(register_path(*it, kFolder));
  ec.clear();
  fs::create_directories(directory_, ec);
  if (ec || !fs::is_directory(directory_)) {
    const std::string reason = ec ? ec.message() : std::string("a file of that name exists");
    remove_created_folders();
    throw Error(directory_.string() + ": cannot create the output folder (" + reason +
                "); choose another folder or fix the permissions");
  }
  // Probe now rather than fail after minutes of computation.
  const fs::path probe = temporary_path("write-test");
  std::string reason;
  const bool ok = write_file(probe, "", reason);
  fs::remove(probe, ec);
  if (!ok) {
    remove_created_folders();
    throw Error(directory_.string() + ": cannot write into the output folder (" + reason +
                "); choose another folder or fix the permissions");
  }
  // Earlier outputs of the command: removed if this run fails or is interrupted.
  for (const std::string& name : outputs_)
    if (fs::is_regular_file(directory_ / name, ec))
      stale_slots_.push_back(register_path(directory_ / name, kFile));
}

OutputDir::~OutputDir() {
  std::error_code ec;  // a destructor must not throw: best effort
  for (const Pending& p : pending_) {
    fs::remove(p.temporary, ec);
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
  std::error_code ec;
  // Innermost first; fs::remove only removes an empty folder, so nobody's files are lost.
  for (auto it = created_.rbegin(); it != created_.rend(); ++it) fs::remove(*it, ec);
}

void OutputDir::remove_stale_outputs(bool keep_written) noexcept {
  std::error_code ec;
  std::string removed;
  for (const std::string& name : outputs_) {
    if (keep_written && std::find(written_.begin(), written_.end(), name) != written_.end()) continue;
    if (fs::is_regular_file(directory_ / name, ec) && fs::remove(directory_ / name, ec))
      removed += (removed.empty() ? "" : ", ") + name;
  }
  if (!removed.empty() && !keep_written)
    std::fprintf(stderr,
                 "revisit: removed the outputs of an earlier run from %s (%s): they are not this run's\n",
                 directory_.c_str(), removed.c_str());
}

fs::path OutputDir::temporary_path(const std::string& name) {
  // Hidden, and unique per process and call, so concurrent runs never share a temporary.
  return directory_ / ("." + name + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter_++));
}

void OutputDir::write(const std::string& name, const std::string& content) {
  if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos)
    throw Error(directory_.string() + ": output file name " + (name.empty() ? "(empty)" : name) +
                " is not a plain file name; give a name without a folder");
  const fs::path temporary = temporary_path(name);
  std::string reason;
  if (!write_file(temporary, content, reason)) {
    std::error_code ec;
    fs::remove(temporary, ec);
    throw Error((directory_ / name).string() + ": cannot write the output file (" + reason +
                "); check the free space and permissions of the folder");
  }
  const auto same =
      std::find_if(pending_.begin(), pending_.end(), [&](const Pending& p) { return p.name == name; });
  const int slot = register_path(temporary, kFile);
  if (same != pending_.end()) {
    std::error_code ec;
    fs::remove(same->temporary, ec);
    unregister_path(same->slot);
    same->temporary = temporary;
    same->slot = slot;
  } else {
    pending_.push_back(Pending{name, temporary, slot});
  }
}

void OutputDir::commit() {
  while (!pending_.empty()) {
    const Pending& p = pending_.front();
    std::error_code ec;
    fs::rename(p.temporary, directory_ / p.name, ec);  // rename(2): atomic replacement
    if (ec)
      throw Error((directory_ / p.name).string() + ": cannot move the output file into place (" +
                  ec.message() + "); check the permissions of the folder");
    unregister_path(p.slot);
    written_.push_back(p.name);
    pending_.erase(pending_.begin());
    committed_ = true;
  }
  committed_ = true;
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

}  // namespace revisit::io
