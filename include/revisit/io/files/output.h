// revisit::io::files atomic outputs — the one output rule of every command: every output file of a
// run is first written to a temporary file in its final folder and renamed into place on
// commit(), so a failed run leaves nothing half-written (DESIGN.md §9), and no new file at all
// if it fails before commit(). Outputs are regular files only: a device, a FIFO, a folder or a
// symbolic link at an output name is refused before any work and never replaced, followed
// or deleted.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace revisit::io::files {

/// An output folder whose files appear together on commit(). Not thread-safe: write from one
/// thread (build contents in parallel, write them at the end).
///
/// Interrupted runs: the first OutputDir installs SIGINT and SIGTERM handlers which remove
/// every uncommitted temporary, the folders created for the run and the stale outputs (see
/// `outputs`), say so on stderr and end the process with the signal (exit 128 + signal).
/// Outputs already committed (plan's plan.json while plan --simulate simulates it) stay, and
/// the message names their folder.
class OutputDir {
 public:
  /// Opens (creating it and its parents if missing) the folder `directory`, resolved as the
  /// system resolves it (`link/../new` is created beside the link's target, and removed from
  /// there); throws revisit::Error naming the folder if it cannot be created or written into.
  /// `outputs` names every file the command may write there, each checked now, before any
  /// work: a name too long for the file system, or held by anything but a regular file (a
  /// device, a FIFO, a folder, a symbolic link, even to a regular file), is refused. Regular
  /// files of those names from an earlier run are removed if this run fails or is
  /// interrupted (an earlier plan.json must not look like this run's answer), and on commit()
  /// those this run did not write are removed (the folder never mixes two runs). Files of
  /// other names are never touched.
  explicit OutputDir(const std::string& directory, std::vector<std::string> outputs = {});
  /// Removes every temporary not committed, the earlier outputs (see `outputs`), and the
  /// folders this object created if they are still empty (a run that failed before commit()
  /// leaves no trace, and nothing stale).
  ~OutputDir();

  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  /// Writes `content` to a temporary file that becomes `name` (a plain file name, no folder)
  /// on commit(); writing the same name twice keeps the last content. Throws revisit::Error
  /// naming the file if it cannot be written, or if the name is not one a regular file may
  /// take there (see the constructor).
  void write(const std::string& name, const std::string& content);

  /// Renames every pending temporary to its final name (replacing an existing regular file
  /// atomically, one file at a time); throws revisit::Error if a name is now held by anything
  /// but a regular file, or a rename fails.
  void commit();

  /// The folder.
  const std::filesystem::path& path() const { return directory_; }
  /// Where `name` will be (or is, once committed).
  std::filesystem::path final_path(const std::string& name) const { return directory_ / name; }
  /// Final names written but not yet committed, in order of first write.
  std::vector<std::string> pending() const;

 private:
  struct Pending {
    std::string name;
    std::filesystem::path temporary;
    int slot = -1;  ///< in the signal handler's registry
  };

  std::filesystem::path temporary_path();
  void check_name(const std::string& name) const;
  void remove_created_folders() noexcept;
  void remove_stale_outputs(bool keep_written) noexcept;

  std::filesystem::path directory_;             ///< as the user gave it (for messages)
  std::filesystem::path physical_;              ///< the same folder without links or `..`
  std::size_t name_max_ = 255;                  ///< longest file name there, bytes
  std::vector<std::filesystem::path> created_;  ///< folders we created (physical), outermost first
  std::vector<Pending> pending_;
  std::vector<std::string> outputs_;              ///< names the command may write
  std::vector<std::string> written_;              ///< names committed by this run
  std::vector<int> stale_slots_, created_slots_;  ///< in the signal handler's registry
  bool committed_ = false;
  unsigned long counter_ = 0;
};

}  // namespace revisit::io::files
