#pragma once
// Outputs are never left looking complete after a failure: write to a
// temporary sibling file, then rename() over the destination on Commit().
// If the writer is destroyed without Commit() the temporary is removed.

#include <fstream>
#include <string>

namespace fgc::util {

class AtomicFileWriter {
 public:
  // Opens "<path>.tmp.<pid>"; throws util::Error naming the path on failure.
  explicit AtomicFileWriter(std::string path, bool binary = false);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  std::ostream& stream() { return out_; }
  const std::string& path() const { return path_; }
  const std::string& temp_path() const { return temp_path_; }
  // Flushes, checks the stream, renames into place. Throws util::Error on failure.
  void Commit();

 private:
  std::string path_;
  std::string temp_path_;
  std::ofstream out_;
  bool committed_ = false;
};

// Writes a whole string atomically.
void WriteFileAtomic(const std::string& path, const std::string& contents);

// Temp path next to `path` for tools that write files themselves (OpenCV
// VideoWriter, FileStorage, matplotlib): write there, then CommitTempFile.
std::string TempPathFor(const std::string& path);
void CommitTempFile(const std::string& temp_path, const std::string& path);

// Creates a directory and its parents; throws util::Error naming it on failure.
void EnsureDirectory(const std::string& dir);

}  // namespace fgc::util
