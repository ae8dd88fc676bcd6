#pragma once
// Shared helpers for the tests that run the built `fgc` (FGC_CLI_PATH):
//   cli_test::Run("leg-solve --leg RF ...") -> exit code, stdout and stderr captured separately;
//   cli_test::ScratchDir dir("name")        -> a fresh unique temp dir, removed at scope exit.
//   cli_test::Background bg({"synth", ...}) -> fgc started without a shell (own process group,
//                                              extra environment, file-size limit), to signal
//                                              it while it runs (interrupt tests).
// The arguments are one /bin/sh string (callers quote paths with spaces themselves).
// $FGC_CLI_OVERRIDE points the tests at another build of fgc.
//
// Namespace fgc::cli_test (not fgc::testing: that would shadow gtest's ::testing inside fgc::*).

#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>
#include <string>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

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
// `fgc <args>` run directly (fork + exec, no shell: a shell would start it with SIGINT ignored
// when backgrounded), stdin /dev/null, stdout and stderr to temporary files. Options: its own
// process group (so Signal(sig, /*group=*/true) is what Ctrl-C does: fgc and its children get
// the signal), extra environment variables, a file-size limit in bytes (RLIMIT_FSIZE with
// SIGXFSZ ignored: writes beyond it fail with EFBIG, standing in for a full disk).
class Background {
 public:
  struct Options {
    std::vector<std::pair<std::string, std::string>> env;
    bool own_group = true;
    long long file_size_limit = -1;
  };
  explicit Background(const std::vector<std::string>& args) : Background(args, Options()) {}
  Background(const std::vector<std::string>& args, const Options& o) {
    char out_tmpl[] = "/tmp/fgc_bg_stdout_XXXXXX", err_tmpl[] = "/tmp/fgc_bg_stderr_XXXXXX";
    const int out_fd = ::mkstemp(out_tmpl), err_fd = ::mkstemp(err_tmpl);
    out_path_ = out_tmpl;
    err_path_ = err_tmpl;
    std::vector<std::string> argv = {CliPath()};
    argv.insert(argv.end(), args.begin(), args.end());
    std::vector<char*> cargv;
    for (std::string& a : argv) cargv.push_back(a.data());
    cargv.push_back(nullptr);
    pid_ = ::fork();
    if (pid_ == 0) {
      if (o.own_group) ::setpgid(0, 0);
      for (const auto& [k, v] : o.env) ::setenv(k.c_str(), v.c_str(), 1);
      if (o.file_size_limit >= 0) {
        ::signal(SIGXFSZ, SIG_IGN);
        const rlim_t lim = static_cast<rlim_t>(o.file_size_limit);
        const struct rlimit rl = {lim, lim};
        ::setrlimit(RLIMIT_FSIZE, &rl);
      }
      const int in_fd = ::open("/dev/null", O_RDONLY);
      ::dup2(in_fd, 0);
      ::dup2(out_fd, 1);
      ::dup2(err_fd, 2);
      ::execv(cargv[0], cargv.data());
      ::_exit(127);
    }
    if (o.own_group && pid_ > 0) ::setpgid(pid_, pid_);  // (no race with the first Signal)
    ::close(out_fd);
    ::close(err_fd);
  }
  ~Background() {
    if (pid_ > 0 && !reaped_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    std::remove(out_path_.c_str());
    std::remove(err_path_.c_str());
  }
  Background(const Background&) = delete;
  Background& operator=(const Background&) = delete;

  pid_t pid() const { return pid_; }
  std::string err() const { return ReadFileText(err_path_); }
  // Polls `ready` every 20 ms until it holds or `timeout_s` passed (or fgc ended); its value.
  bool WaitFor(const std::function<bool()>& ready, double timeout_s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (!ready()) {
      if (std::chrono::steady_clock::now() > end || Ended()) return ready();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return true;
  }
  // Sends `sig` to fgc, or with `group` to its whole process group (fgc and its children).
  void Signal(int sig, bool group) {
    if (pid_ > 0 && !reaped_) ::kill(group ? -pid_ : pid_, sig);
  }
  // Waits for the end (SIGKILL after `timeout_s`: code 124); code -1 when a signal ended it.
  CliResult Wait(int timeout_s = 60) {
    CliResult r;
    WaitFor([] { return false; }, timeout_s);  // until fgc ends or the timeout
    if (!reaped_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, &status_, 0);
      reaped_ = true;
      r.code = 124;
    } else {
      r.code = WIFEXITED(status_) ? WEXITSTATUS(status_) : -1;
    }
    r.out = ReadFileText(out_path_);
    r.err = ReadFileText(err_path_);
    return r;
  }

 private:
  bool Ended() {
    if (!reaped_ && ::waitpid(pid_, &status_, WNOHANG) == pid_) reaped_ = true;
    return reaped_;
  }
  pid_t pid_ = -1;
  int status_ = 0;
  bool reaped_ = false;
  std::string out_path_, err_path_;
};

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
