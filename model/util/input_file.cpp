#include "fgc/util/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace fgc::util {

namespace {

const char* FileTypeName(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a file";
}

Status CheckStat(const std::string& path, const struct stat& st, std::uint64_t max_bytes,
                 const std::string& what) {
  if (!S_ISREG(st.st_mode))
    return InvalidArgument(path + ": not a regular file (" + FileTypeName(st.st_mode) +
                           "); expected " + what);
  const auto size = static_cast<std::uint64_t>(st.st_size);
  if (size > max_bytes)
    return InvalidArgument(path + ": " + DescribeBytes(size) +
                           (size >= 1024 ? " (" + std::to_string(size) + " bytes)" : "") +
                           " is over the " + DescribeBytes(max_bytes) + " limit for " + what +
                           "; expected a smaller file (FGC_MAX_INPUT_BYTES=<bytes> " +
                           "raises the limit)");
  return Status::Ok();
}

Status OpenError(const std::string& path, int err, const std::string& what) {
  if (err == ENOENT || err == ENOTDIR)
    return NotFound(path + ": cannot open file (no such file); expected " + what);
  return IoError(path + ": cannot read " + what + ": " + std::strerror(err));
}

}  // namespace

Expected<std::uint64_t> MaxInputBytes(std::uint64_t default_limit) {
  const char* env = std::getenv("FGC_MAX_INPUT_BYTES");
  if (env == nullptr) return default_limit;
  const std::string s = env;
  std::uint64_t v = 0;
  bool ok = !s.empty() && s.size() <= 18;
  for (char c : s) {
    if (c < '0' || c > '9') {
      ok = false;
      break;
    }
    v = v * 10 + static_cast<std::uint64_t>(c - '0');
  }
  if (!ok || v == 0)
    return InvalidArgument("FGC_MAX_INPUT_BYTES: expected a whole number of bytes > 0, got '" + s +
                           "'");
  return v;
}

std::string DescribeBytes(std::uint64_t bytes) {
  const struct {
    std::uint64_t unit;
    const char* name;
  } units[] = {{kGiB, "GiB"}, {kMiB, "MiB"}, {std::uint64_t{1} << 10, "KiB"}};
  for (const auto& u : units)
    if (bytes >= u.unit) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.3g %s", static_cast<double>(bytes) / u.unit, u.name);
      return buf;
    }
  return std::to_string(bytes) + (bytes == 1 ? " byte" : " bytes");
}

Status CheckInputFile(const std::string& path, std::uint64_t max_bytes, const std::string& what) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return OpenError(path, errno, what);
  return CheckStat(path, st, max_bytes, what);
}

Expected<int> OpenInputFile(const std::string& path, std::uint64_t max_bytes,
                            const std::string& what, std::uint64_t* size) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return OpenError(path, errno, what);
  struct stat st {};
  Status s =
      ::fstat(fd, &st) == 0 ? CheckStat(path, st, max_bytes, what) : OpenError(path, errno, what);
  if (s.ok()) {
    const int flags = ::fcntl(fd, F_GETFL);
    if (flags >= 0) ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
  }
  if (!s.ok()) {
    ::close(fd);
    return s;
  }
  if (size) *size = static_cast<std::uint64_t>(st.st_size);
  return fd;
}

Expected<std::string> ReadInputFile(const std::string& path, std::uint64_t max_bytes,
                                    const std::string& what) {
  std::uint64_t size = 0;
  auto fd = OpenInputFile(path, max_bytes, what, &size);
  FGC_RETURN_IF_ERROR(fd);
  std::string text;
  text.reserve(static_cast<std::size_t>(size));
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(*fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(*fd);
      return IoError(path + ": read error: " + std::strerror(err));
    }
    if (n == 0) break;
    text.append(buf, static_cast<std::size_t>(n));
    if (text.size() > max_bytes) {
      ::close(*fd);
      return InvalidArgument(path + ": grew past the " + DescribeBytes(max_bytes) + " limit for " +
                             what + " while it was read; expected a smaller file");
    }
  }
  ::close(*fd);
  return text;
}

namespace {
Status WithMissingMessage(Status s, const std::string& missing_message) {
  if (s.code() == StatusCode::kNotFound && !missing_message.empty())
    return NotFound(missing_message);
  return s;
}
}  // namespace

Expected<std::string> ReadYamlFile(const std::string& path, const std::string& what,
                                   const std::string& missing_message) {
  FGC_ASSIGN_OR_RETURN(const std::uint64_t limit, MaxInputBytes(kMaxYamlBytes));
  auto text = ReadInputFile(path, limit, what);
  if (!text.ok()) return WithMissingMessage(text.status(), missing_message);
  return text;
}

Status CheckYamlFile(const std::string& path, const std::string& what,
                     const std::string& missing_message) {
  FGC_ASSIGN_OR_RETURN(const std::uint64_t limit, MaxInputBytes(kMaxYamlBytes));
  return WithMissingMessage(CheckInputFile(path, limit, what), missing_message);
}

}  // namespace fgc::util
