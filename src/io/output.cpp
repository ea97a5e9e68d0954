#include "revisit/io/output.h"

#include <unistd.h>

#include <algorithm>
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

}  // namespace

OutputDir::OutputDir(const std::string& directory) : directory_(directory) {
  if (directory.empty()) throw Error("output folder: the name is empty; give a folder name");
  // Remember which folders do not exist yet, so that an uncommitted run can remove them.
  std::error_code ec;
  fs::path absolute = fs::absolute(directory_, ec).lexically_normal();
  if (!absolute.has_filename()) absolute = absolute.parent_path();  // "out/" is "out"
  for (fs::path p = absolute; !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
    created_.insert(created_.begin(), p);
    if (p == p.parent_path()) break;
  }
  ec.clear();
  fs::create_directories(directory_, ec);
  if (ec || !fs::is_directory(directory_)) {
    const std::string reason = ec ? ec.message() : std::string("a file of that name exists");
    remove_created_folders();
    throw Error(directory_.string() + ": cannot create the output folder (" +
                reason + "); choose another folder or fix the permissions");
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
}

OutputDir::~OutputDir() {
  std::error_code ec;  // a destructor must not throw: best effort
  for (const Pending& p : pending_) fs::remove(p.temporary, ec);
  if (!committed_) remove_created_folders();
}

void OutputDir::remove_created_folders() noexcept {
  std::error_code ec;
  // Innermost first; fs::remove only removes an empty folder, so nobody's files are lost.
  for (auto it = created_.rbegin(); it != created_.rend(); ++it) fs::remove(*it, ec);
}

fs::path OutputDir::temporary_path(const std::string& name) {
  // Hidden, and unique per process and call, so concurrent runs never share a temporary.
  return directory_ / ("." + name + ".tmp-" + std::to_string(::getpid()) + "-" +
                       std::to_string(counter_++));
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
  const auto same = std::find_if(pending_.begin(), pending_.end(),
                                 [&](const Pending& p) { return p.name == name; });
  if (same != pending_.end()) {
    std::error_code ec;
    fs::remove(same->temporary, ec);
    same->temporary = temporary;
  } else {
    pending_.push_back(Pending{name, temporary});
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
    pending_.erase(pending_.begin());
    committed_ = true;
  }
  committed_ = true;
}

std::vector<std::string> OutputDir::pending() const {
  std::vector<std::string> names;
  for (const Pending& p : pending_) names.push_back(p.name);
  return names;
}

}  // namespace revisit::io
