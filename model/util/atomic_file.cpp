#include "model/util/atomic_file.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <system_error>

#include "model/util/status.h"

namespace fgc::util {

std::string TempPathFor(const std::string& path) {
  // Keep the extension last so tools that pick a format from it still work.
  std::filesystem::path p(path);
  std::string stem = p.stem().string();
  std::string ext = p.extension().string();
  std::filesystem::path tmp =
      p.parent_path() / ("." + stem + ".tmp." + std::to_string(::getpid()) + ext);
  return tmp.string();
}

void CommitTempFile(const std::string& temp_path, const std::string& path) {
  std::error_code ec;
  std::filesystem::rename(temp_path, path, ec);
  if (ec) {
    std::error_code cleanup;  // (its own code: the rename's reason must survive the cleanup)
    std::filesystem::remove(temp_path, cleanup);
    throw Error("cannot move output into place: " + path + ": " + ec.message());
  }
}

AtomicFileWriter::AtomicFileWriter(std::string path, bool binary)
    : path_(std::move(path)), temp_path_(TempPathFor(path_)) {
  if (path_.empty()) throw Error("cannot write an output file with an empty name");
  out_.open(temp_path_, binary ? std::ios::out | std::ios::binary | std::ios::trunc
                               : std::ios::out | std::ios::trunc);
  if (!out_) throw Error("cannot open output file for writing: " + path_);
  out_.precision(10);
}

AtomicFileWriter::~AtomicFileWriter() {
  if (!committed_) {
    out_.close();
    std::error_code ec;
    std::filesystem::remove(temp_path_, ec);
  }
}

void AtomicFileWriter::Commit() {
  out_.flush();
  if (!out_) throw Error("write failed: " + path_);
  out_.close();
  CommitTempFile(temp_path_, path_);
  committed_ = true;
}

void WriteFileAtomic(const std::string& path, const std::string& contents) {
  AtomicFileWriter w(path, /*binary=*/true);
  w.stream() << contents;
  w.Commit();
}

void EnsureDirectory(const std::string& dir) {
  if (dir.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw Error("cannot create directory: " + dir + (ec ? ": " + ec.message() : ""));
}

}  // namespace fgc::util
