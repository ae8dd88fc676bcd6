#pragma once
// Shared helpers for the tests that run the built `fgc` (FGC_CLI_PATH):
//   cli_test::Run("leg-solve --leg RF ...") -> exit code, stdout and stderr captured separately;
//   cli_test::ScratchDir dir("name")        -> a fresh unique temp dir, removed at scope exit.
// The arguments are one /bin/sh string (callers quote paths with spaces themselves).
// $FGC_CLI_OVERRIDE points the tests at another build of fgc.
//
// Namespace fgc::cli_test (not fgc::testing: that would shadow gtest's ::testing inside fgc::*).

#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <system_error>

namespace fgc::cli_test {

struct CliResult {
  int code = -1;    // exit code; -1 when the process did not exit normally (signal)
  std::string out;  // stdout
  std::string err;  // stderr
  // stdout then stderr (for tests that only look for a substring anywhere).
  std::string all() const { return out + err; }
};

inline std::string CliPath() {
  const char* env = std::getenv("FGC_CLI_OVERRIDE");
  return env ? env : FGC_CLI_PATH;
}

inline std::string ReadFileText(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// Runs `fgc <args>` through /bin/sh with stdin from /dev/null. `timeout_s` > 0 wraps it in
// coreutils timeout(1), so a hang fails the test (exit code 124) instead of blocking ctest.
// `cwd` non-empty: run in that directory (relative paths in args resolve there).
inline CliResult Run(const std::string& args, int timeout_s = 0, const std::string& cwd = "") {
  CliResult r;
  char err_path[] = "/tmp/fgc_cli_stderr_XXXXXX";
  const int fd = ::mkstemp(err_path);
  if (fd < 0) return r;
  ::close(fd);
  std::string cmd = cwd.empty() ? "" : "cd '" + cwd + "' && ";
  cmd += timeout_s > 0 ? "timeout -k 5 " + std::to_string(timeout_s) + " " : "";
  cmd += "'" + CliPath() + "' " + args + " </dev/null 2>'" + err_path + "'";
  if (FILE* p = ::popen(cmd.c_str(), "r")) {
    char buf[4096];
    while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) r.out.append(buf, n);
    const int status = ::pclose(p);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  r.err = ReadFileText(err_path);
  std::remove(err_path);
  return r;
}

// The first line of `err` written in a third-party log format, or "" (issue 12 item 13: no
// glog lines from Ceres, no apriltag debug_print "file.c:457:func(): WRN:", no OpenCV
// "[ WARN:" / "[ERROR:" lines, no GStreamer "(gst-...)" / "GStreamer-" warnings, no FFmpeg
// "[mjpeg @ 0x...]" chatter).
inline std::string ForeignLogLine(const std::string& err) {
  static const std::regex kForeign(
      "^([IWEF][0-9]{4,8} [0-9:.]+ +[0-9]+ [^ ]+:[0-9]+\\]|WARNING: Logging before "
      "InitGoogleLogging|[A-Za-z_0-9]+\\.c:[0-9]+:[A-Za-z_0-9]+\\(\\): |\\[ ?(WARN|ERROR|INFO):|"
      "\\(gst-|\\(.*:[0-9]+\\): GStreamer-|GStreamer-|\\[[a-z0-9_]+ @ 0x[0-9a-f]+\\])");
  std::istringstream in(err);
  std::string line;
  while (std::getline(in, line))
    if (std::regex_search(line, kForeign)) return line;
  return "";
}

// A unique, empty directory under the system temp dir; removed (recursively) on destruction.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name) {
    std::string tmpl =
        (std::filesystem::temp_directory_path() / ("fgc_" + name + "_XXXXXX")).string();
    if (::mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp failed: " + tmpl);
    path_ = tmpl;
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  // Path of `name` inside the directory, as a string.
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }
  std::string str() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace fgc::cli_test
