#pragma once
// Outputs are never left looking complete after a failure: write to a
// temporary sibling file, then rename() over the destination on Commit().
// If the writer is destroyed without Commit() the temporary is removed.

#include <fstream>
#include <string>
#include <vector>

#include "fgc/util/status.h"

namespace fgc::util {

class AtomicFileWriter {
 public:
  // Opens "<path>.tmp.<pid>". A failure (naming the path) is kept in status() and returned by
  // Commit(); writes to a writer that failed to open go nowhere.
  explicit AtomicFileWriter(std::string path, bool binary = false);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  std::ostream& stream() { return out_; }
  const std::string& path() const { return path_; }
  const std::string& temp_path() const { return temp_path_; }
  const Status& status() const { return status_; }  // the failure to open, if any
  // Flushes, checks the stream, renames into place; IoError naming the path on failure.
  Status Commit();

 private:
  std::string path_;
  std::string temp_path_;
  std::ofstream out_;
  Status status_;
  bool committed_ = false;
};

// Writes a whole string atomically; IoError naming the path on failure.
Status WriteFileAtomic(const std::string& path, const std::string& contents);

// Temp path next to `path` for tools that write files themselves (OpenCV
// VideoWriter, FileStorage, matplotlib): write there, then CommitTempFile.
// The name is registered as a temporary of this process (see RemoveRegisteredTemps).
std::string TempPathFor(const std::string& path);
// IoError "cannot move output into place: <path>: <reason>" (the temporary is removed).
Status CommitTempFile(const std::string& temp_path, const std::string& path);

// Temporaries of this process: every TempPathFor name and every OutputSet staging folder is
// registered until it is committed or removed. RemoveRegisteredTemps() deletes all of them
// (files and folders, recursively); the CLI's SIGINT/SIGTERM handling calls it before exiting.
// Commits hold the registry's lock, so an interrupt waits for a commit in progress to finish.
void RegisterTemp(const std::string& path);
void UnregisterTemp(const std::string& path);
void RemoveRegisteredTemps();

// All outputs of one command, committed together: a failed run leaves none of them (neither
// the final names nor temporaries). Each output is staged beside its destination (same folder,
// so the final rename cannot cross file systems); File()/Folder() check at once that the
// destination can be written, so a late failure is rare. Commit() renames everything into
// place; the destructor without Commit() removes every staged temporary.
//   util::OutputSet outs;
//   FGC_ASSIGN_OR_RETURN(const std::string csv, outs.File(a.out));  // checks now
//   FGC_ASSIGN_OR_RETURN(const std::string dir, outs.Folder(a.report));
//   ... write csv and into dir ...
//   FGC_RETURN_IF_ERROR(outs.Commit());
// (The CLI uses cli::Outputs, which wraps it and throws.)
class OutputSet {
 public:
  OutputSet() = default;
  ~OutputSet();
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;

  // Stages the file `path` and returns the temporary to write instead ("<dir>/.<stem>.tmp.<pid>
  // <ext>", same extension, created empty now). IoError "cannot open output file for writing:
  // <path>: <reason>" when it cannot be created (missing or unwritable folder, `path` is a
  // folder, the same path staged twice).
  Expected<std::string> File(const std::string& path);
  // Stages the folder `dir` and returns a staging folder beside it to write into (created now,
  // with `dir`'s missing parents). Commit moves the staged files into `dir` (created; files of
  // the same name replaced, other files kept) or, with `replace`, puts the staging folder in
  // place of `dir` (the old folder is removed). IoError "cannot create directory: <dir>:
  // <reason>" when `dir` exists and is not a folder or its parent is not writable.
  Expected<std::string> Folder(const std::string& dir, bool replace = false);
  // Drops a staged output (e.g. a figure that was not made): it is removed and not committed.
  void Discard(const std::string& path);
  // `text` with every staged temporary path replaced by its destination (for messages).
  std::string Destinations(std::string text) const;
  // `s` with Destinations() applied to its message, so errors name the outputs, not their
  // temporaries.
  Status WithDestinations(const Status& s) const;
  // Renames every staged output into place; IoError (and the rest are removed) if one cannot
  // be moved.
  Status Commit();

 private:
  struct Entry {
    std::string path, temp;
    bool folder = false, replace = false;
  };
  std::vector<Entry> entries_;
  bool committed_ = false;
};

// Creates a directory and its parents; IoError naming it on failure.
Status EnsureDirectory(const std::string& dir);

}  // namespace fgc::util
