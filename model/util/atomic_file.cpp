#include "fgc/util/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <set>
#include <system_error>

#include "fgc/util/status.h"

namespace fgc::util {
namespace fs = std::filesystem;

namespace {

// The temporaries of this process. Leaked on purpose: usable until the very end (an interrupt
// may come during static destruction).
struct TempRegistry {
  std::recursive_mutex mutex;
  std::set<std::string> paths;
};
TempRegistry& Registry() {
  static TempRegistry* r = new TempRegistry;
  return *r;
}
using Lock = std::lock_guard<std::recursive_mutex>;

// Under the registry's lock: an interrupt's RemoveRegisteredTemps() (the CLI's signal thread)
// must not walk the same tree at the same time. Two concurrent remove_all() each stop at the
// first entry the other removed (ENOENT), which left a half-removed staging folder behind
// (Reliability.DemoInterruptedKeepsTheOldFolder, ~1 run in 6).
void RemoveTemp(const std::string& path) {
  Lock lock(Registry().mutex);
  std::error_code ec;
  fs::remove_all(path, ec);
  Registry().paths.erase(path);
}

// "dir/" -> "dir"; "." / ".." / "x/." -> the absolute folder (so it has a name to stage beside).
std::string FolderName(const std::string& dir) {
  fs::path p = fs::path(dir).lexically_normal();
  std::string s = p.string();
  if (s.size() > 1 && s.back() == '/') s.pop_back();
  const std::string name = fs::path(s).filename().string();
  if (name.empty() || name == "." || name == "..") {
    s = fs::absolute(s).lexically_normal().string();
    if (s.size() > 1 && s.back() == '/') s.pop_back();
  }
  return s;
}

}  // namespace

void RegisterTemp(const std::string& path) {
  Lock lock(Registry().mutex);
  Registry().paths.insert(path);
}

void UnregisterTemp(const std::string& path) {
  Lock lock(Registry().mutex);
  Registry().paths.erase(path);
}

void RemoveRegisteredTemps() {
  Lock lock(Registry().mutex);
  for (const std::string& p : Registry().paths) {
    // The main thread may still be adding a file to a staging folder (remove_all then fails
    // with "directory not empty"): try again a few times.
    std::error_code ec, exists_ec;
    for (int attempt = 0; attempt < 5 && (fs::remove_all(p, ec), fs::exists(p, exists_ec));
         ++attempt) {
    }
  }
  Registry().paths.clear();
}

std::string TempPathFor(const std::string& path) {
  // Keep the extension last so tools that pick a format from it still work.
  fs::path p(path);
  std::string stem = p.stem().string();
  std::string ext = p.extension().string();
  fs::path tmp = p.parent_path() / ("." + stem + ".tmp." + std::to_string(::getpid()) + ext);
  RegisterTemp(tmp.string());
  return tmp.string();
}

Status CommitTempFile(const std::string& temp_path, const std::string& path) {
  Lock lock(Registry().mutex);  // an interrupt waits until the file is in place
  std::error_code ec;
  fs::rename(temp_path, path, ec);
  if (ec) {
    RemoveTemp(temp_path);
    return IoError("cannot move output into place: " + path + ": " + ec.message());
  }
  UnregisterTemp(temp_path);
  return Status::Ok();
}

AtomicFileWriter::AtomicFileWriter(std::string path, bool binary)
    : path_(std::move(path)), temp_path_(TempPathFor(path_)) {
  out_.precision(10);
  if (path_.empty()) {
    UnregisterTemp(temp_path_);
    committed_ = true;  // nothing to remove
    status_ = IoError("cannot write an output file with an empty name");
    return;
  }
  out_.open(temp_path_, binary ? std::ios::out | std::ios::binary | std::ios::trunc
                               : std::ios::out | std::ios::trunc);
  if (!out_) {
    UnregisterTemp(temp_path_);
    committed_ = true;  // nothing to remove
    status_ = IoError("cannot open output file for writing: " + path_);
  }
}

AtomicFileWriter::~AtomicFileWriter() {
  if (!committed_) {
    out_.close();
    RemoveTemp(temp_path_);
  }
}

Status AtomicFileWriter::Commit() {
  FGC_RETURN_IF_ERROR(status_);
  FGC_CHECK(!committed_, "AtomicFileWriter committed twice");
  out_.flush();
  if (!out_) return IoError("write failed: " + path_);
  out_.close();
  committed_ = true;  // CommitTempFile removes the temporary when the rename fails
  return CommitTempFile(temp_path_, path_);
}

Status WriteFileAtomic(const std::string& path, const std::string& contents) {
  AtomicFileWriter w(path, /*binary=*/true);
  w.stream() << contents;
  return w.Commit();
}

Status EnsureDirectory(const std::string& dir) {
  if (dir.empty()) return Status::Ok();
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    return IoError("cannot create directory: " + dir + (ec ? ": " + ec.message() : ""));
  return Status::Ok();
}

// ---- OutputSet -----------------------------------------------------------------------------

OutputSet::~OutputSet() {
  if (committed_) return;
  for (const Entry& e : entries_) RemoveTemp(e.temp);
}

Expected<std::string> OutputSet::File(const std::string& path) {
  const std::string fail = "cannot open output file for writing: " + path + ": ";
  if (path.empty()) return IoError("cannot open output file for writing: empty file name");
  for (const Entry& e : entries_)
    if (fs::path(e.path).lexically_normal() == fs::path(path).lexically_normal())
      return IoError(fail + "given for two outputs of this command");
  std::error_code ec;
  if (fs::is_directory(path, ec)) return IoError(fail + "is a folder; expected a file name");
  const std::string temp = TempPathFor(path);
  // Create the temporary now: the real test that the folder takes new files (access() says
  // yes to root for /proc or a read-only mount).
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) {
    const int err = errno;
    UnregisterTemp(temp);
    return IoError(fail + std::strerror(err));
  }
  ::close(fd);
  entries_.push_back({path, temp, false, false});
  return temp;
}

Expected<std::string> OutputSet::Folder(const std::string& dir_in, bool replace) {
  const std::string dir = FolderName(dir_in);
  const std::string fail = "cannot create directory: " + dir_in + ": ";
  for (const Entry& e : entries_)
    if (fs::path(e.path).lexically_normal() == fs::path(dir).lexically_normal())
      return IoError(fail + "given for two outputs of this command");
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    return IoError(fail + std::make_error_code(std::errc::not_a_directory).message());
  const std::string parent = fs::path(dir).parent_path().string();
  if (!parent.empty()) FGC_RETURN_IF_ERROR(EnsureDirectory(parent));
  const std::string temp = TempPathFor(dir);
  fs::remove_all(temp, ec);  // a stale one of an earlier process with our pid
  if (!fs::create_directory(temp, ec) || ec) {
    UnregisterTemp(temp);
    return IoError(fail + (ec ? ec.message() : std::string("cannot create a folder beside it")));
  }
  entries_.push_back({dir, temp, true, replace});
  return temp;
}

void OutputSet::Discard(const std::string& path) {
  for (auto it = entries_.begin(); it != entries_.end(); ++it)
    if (it->path == path || it->temp == path) {
      RemoveTemp(it->temp);
      entries_.erase(it);
      return;
    }
}

std::string OutputSet::Destinations(std::string text) const {
  for (const Entry& e : entries_)
    for (std::size_t at = text.find(e.temp); at != std::string::npos;
         at = text.find(e.temp, at + e.path.size()))
      text.replace(at, e.temp.size(), e.path);
  return text;
}

Status OutputSet::WithDestinations(const Status& s) const {
  return s.ok() ? s : Status(s.code(), Destinations(s.message()));
}

namespace {

// Moves the files of `staging` into `dir` (created), replacing files of the same name.
Status MergeFolder(const std::string& staging, const std::string& dir) {
  FGC_RETURN_IF_ERROR(EnsureDirectory(dir));
  std::vector<fs::path> files;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(staging, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    const fs::path rel = fs::relative(it->path(), staging);
    if (it->is_directory()) {
      FGC_RETURN_IF_ERROR(EnsureDirectory((fs::path(dir) / rel).string()));
    } else {
      files.push_back(rel);
    }
  }
  if (ec) return IoError("cannot read staged outputs: " + staging + ": " + ec.message());
  for (const fs::path& rel : files) {
    fs::rename(fs::path(staging) / rel, fs::path(dir) / rel, ec);
    if (ec)
      return IoError("cannot move output into place: " + (fs::path(dir) / rel).string() + ": " +
                     ec.message());
  }
  fs::remove_all(staging, ec);
  return Status::Ok();
}

// Puts `staging` in place of the folder `dir` (removing the old one).
Status ReplaceFolder(const std::string& staging, const std::string& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) {
    fs::rename(staging, dir, ec);
    if (ec) return IoError("cannot move output into place: " + dir + ": " + ec.message());
    return Status::Ok();
  }
  const fs::path d(dir);
  const fs::path aside =
      d.parent_path() / ("." + d.filename().string() + ".old." + std::to_string(::getpid()));
  fs::remove_all(aside, ec);
  fs::rename(dir, aside, ec);
  if (ec) return MergeFolder(staging, dir);  // e.g. the current directory: merge into it
  fs::rename(staging, dir, ec);
  if (ec) {
    std::error_code ec2;
    fs::rename(aside, dir, ec2);
    return IoError("cannot move output into place: " + dir + ": " + ec.message());
  }
  fs::remove_all(aside, ec);
  return Status::Ok();
}

}  // namespace

Status OutputSet::Commit() {
  if (committed_) return Status::Ok();
  Lock lock(Registry().mutex);  // an interrupt waits until every output is in place
  while (!entries_.empty()) {
    const Entry e = entries_.front();
    const Status s = !e.folder   ? CommitTempFile(e.temp, e.path)
                     : e.replace ? ReplaceFolder(e.temp, e.path)
                                 : MergeFolder(e.temp, e.path);
    if (!s.ok()) {
      RemoveTemp(e.temp);
      entries_.erase(entries_.begin());
      return s;  // the destructor removes the others
    }
    UnregisterTemp(e.temp);
    entries_.erase(entries_.begin());
  }
  committed_ = true;
  return Status::Ok();
}

}  // namespace fgc::util
