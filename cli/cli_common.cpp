#include "cli/cli_common.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <thread>
#include <utility>

#include "cli/commands.h"
#include "fgc/util/atomic_file.h"
#include "fgc/util/csv.h"
#include "fgc/util/input_file.h"
#include "fgc/util/json_text.h"
#include "fgc/util/runtime_paths.h"

namespace fgc::cli {

void RegisterAllCommands(CLI::App& app, Context& ctx) {
  RegisterModelCommands(app, ctx);
  RegisterFgcCommands(app, ctx);
  RegisterVisionCommands(app, ctx);
  RegisterPointsCommands(app, ctx);
  RegisterAnalysisCommands(app, ctx);
  RegisterCalibCommands(app, ctx);
  RegisterDemoCommands(app, ctx);
  RegisterTagCommands(app, ctx);
  RegisterSegmentCommands(app, ctx);
  RegisterWalkCommands(app, ctx);
}

// Text from data files is quoted (no raw control bytes, one line).
int PrintError(const std::string& what, bool usage) {
  std::cerr << "fgc: error: " << TerminalSafe(what) << "\n"
            << (usage ? "Run with --help for usage.\n" : "");
  return usage ? 2 : 1;
}

void RejectEmptyValues(const CLI::App& app) {
  for (const CLI::Option* o : app.get_options()) {
    if (o->count() == 0 || o->get_items_expected_max() == 0) continue;  // not given, or a flag
    for (const std::string& v : o->results())
      if (v.empty())
        throw UsageError(o->get_name() +
                         ": got an empty value (an unset shell variable?); expected a file name "
                         "or value");
  }
  for (const CLI::App* sub : app.get_subcommands()) RejectEmptyValues(*sub);
}

std::string DataDir() { return util::ShareDir(); }

std::string ScriptsDir() {
  if (const char* env = std::getenv("FGC_SCRIPTS_DIR"); env != nullptr && *env != '\0') return env;
  return util::InstalledShareDir();
}

std::string DefaultRobotPath() { return DataDir() + "/robots/ef1.yaml"; }

model::RobotModel LoadRobotFile(const std::string& path) {
  model::RobotModel robot = util::ValueOrThrow(model::LoadRobot(path));
  RecordInput(path);
  return robot;
}

namespace {

// One record per process: the CLI is the edge that knows the command line; library functions
// take the record as an argument.
struct RunRecord {
  std::mutex mutex;
  std::vector<std::string> command_line;
  std::vector<std::string> inputs;
  std::map<std::string, util::InputRecord> hashed;
};

RunRecord& Record() {
  static RunRecord record;
  return record;
}

}  // namespace

void RecordCommandLine(int argc, char** argv) {
  RunRecord& r = Record();
  const std::lock_guard<std::mutex> lock(r.mutex);
  r.command_line.assign(argv, argv + argc);
}

void RecordInput(const std::string& path) {
  RunRecord& r = Record();
  const std::lock_guard<std::mutex> lock(r.mutex);
  if (std::find(r.inputs.begin(), r.inputs.end(), path) == r.inputs.end()) r.inputs.push_back(path);
}

ScopedRunRecord::ScopedRunRecord(int argc, char** argv) {
  RunRecord& r = Record();
  const std::lock_guard<std::mutex> lock(r.mutex);
  command_line_ = std::exchange(r.command_line, std::vector<std::string>(argv, argv + argc));
  inputs_ = std::exchange(r.inputs, {});
}

ScopedRunRecord::~ScopedRunRecord() {
  RunRecord& r = Record();
  const std::lock_guard<std::mutex> lock(r.mutex);
  r.command_line = std::move(command_line_);
  r.inputs = std::move(inputs_);
}

util::Provenance RunProvenance() {
  RunRecord& r = Record();
  const std::lock_guard<std::mutex> lock(r.mutex);
  util::Provenance p = util::CurrentProvenance(r.command_line);
  for (const std::string& path : r.inputs) {
    auto it = r.hashed.find(path);
    if (it == r.hashed.end()) {
      util::Provenance one;
      util::AddInput(one, path);
      it = r.hashed.emplace(path, one.inputs.front()).first;
    }
    if (!it->second.sha256.empty()) p.inputs.push_back(it->second);
  }
  return p;
}

std::vector<double> ParseListFlag(const std::string& flag, const std::string& value,
                                  std::size_t expected_count) {
  auto list = util::ParseDoubleList(value, flag, expected_count);
  if (!list.ok()) throw UsageError(list.status().message());
  return std::move(list).value();
}

std::array<double, 3> ParseVec3Flag(const std::string& flag, const std::string& value) {
  std::vector<double> v = ParseListFlag(flag, value, 3);
  return {v[0], v[1], v[2]};
}

std::vector<std::string> ParseNamesFlag(const std::string& flag, const std::string& value) {
  auto names = util::SplitNames(value);
  if (!names.ok()) throw UsageError(flag + ": " + names.status().message());
  return std::move(names).value();
}

std::vector<int> ParseIdsFlag(const std::string& flag, const std::string& value) {
  auto id = [&](const std::string& item, const std::string& digits) {
    if (digits.empty() || digits.size() > 9 ||
        digits.find_first_not_of("0123456789") != std::string::npos)
      throw UsageError(flag + ": expected tag ids like 0,1,4-7, got '" + item + "'");
    return std::stoi(digits);
  };
  std::vector<int> ids;
  for (const std::string& item : ParseNamesFlag(flag, value)) {
    const auto dash = item.find('-');
    if (dash == std::string::npos) {
      ids.push_back(id(item, item));
      continue;
    }
    const int a = id(item, item.substr(0, dash)), b = id(item, item.substr(dash + 1));
    if (b < a || b - a > 1000)
      throw UsageError(flag + ": expected a range FIRST-LAST of at most 1001 ids, got '" + item +
                       "'");
    for (int i = a; i <= b; ++i) ids.push_back(i);
  }
  return ids;
}

CLI::Validator InputFile(InputKind kind, const std::string& what) {
  const std::uint64_t limit = kind == InputKind::kYaml       ? util::kMaxYamlBytes
                              : kind == InputKind::kCsvTable ? util::kMaxCsvTableBytes
                                                             : util::kMaxCsvStreamBytes;
  return CLI::Validator(
      [limit, what](std::string& path) -> std::string {
        const auto max_bytes = util::MaxInputBytes(limit);
        if (!max_bytes.ok()) return max_bytes.status().message();
        const util::Status s = util::CheckInputFile(path, *max_bytes, what);
        if (s.ok()) RecordInput(path);
        return s.ok() || s.code() == util::StatusCode::kNotFound ? std::string() : s.message();
      },
      "", "input file");
}

namespace {
std::vector<std::string>& FigureFormatsStore() {
  static std::vector<std::string> formats = {"png"};
  return formats;
}
bool DefaultFigureFormat() { return FigureFormats() == std::vector<std::string>{"png"}; }
}  // namespace

const std::vector<std::string>& FigureFormats() { return FigureFormatsStore(); }

std::string JoinedFigureFormats() {
  std::string s;
  for (const std::string& f : FigureFormats()) s += (s.empty() ? "" : ",") + f;
  return s;
}

void AddFigureFormatFlag(CLI::App* sub) {
  sub->add_option("--figure-format",
                  "Figure file format: png, pdf or svg, or a comma list "
                  "(png,pdf); every figure FOO.png is then written as "
                  "FOO.<format> for each (default png)")
      ->type_name("FMT[,FMT...]")
      ->check(CLI::Validator(
          [](std::string& value) -> std::string {
            std::vector<std::string> formats;
            std::size_t begin = 0;
            while (true) {
              const std::size_t comma = value.find(',', begin);
              const std::string f = value.substr(begin, comma - begin);
              if (f != "png" && f != "pdf" && f != "svg")
                return "expected png, pdf or svg, or a comma list of them (png,pdf), got '" +
                       value + "'";
              if (std::find(formats.begin(), formats.end(), f) == formats.end())
                formats.push_back(f);
              if (comma == std::string::npos) break;
              begin = comma + 1;
            }
            FigureFormatsStore() = formats;
            return "";
          },
          "", "figure format"));
}

std::string FigureFile(Outputs& outputs, const std::string& path) {
  if (DefaultFigureFormat()) return outputs.File(path);
  std::string first;
  for (const std::string& f : FigureFormats()) {
    const std::string staged =
        outputs.File(std::filesystem::path(path).replace_extension(f).string());
    if (first.empty()) first = staged;
  }
  return first;
}

void CheckOutputsAreNotInputs(const std::vector<PathArg>& inputs,
                              const std::vector<PathArg>& outputs) {
  // stat() follows symlinks and resolves ., .. and relative paths, so (st_dev, st_ino) is the
  // identity of the file (or folder) itself, whatever path or hard link names it.
  for (const PathArg& in : inputs) {
    struct stat si {};
    if (in.path.empty() || ::stat(in.path.c_str(), &si) != 0) continue;
    for (const PathArg& out : outputs) {
      struct stat so {};
      if (out.path.empty() || ::stat(out.path.c_str(), &so) != 0) continue;
      if (si.st_dev == so.st_dev && si.st_ino == so.st_ino)
        throw UsageError(out.what + ": " + out.path +
                         (out.path == in.path
                              ? " is also the input " + in.what
                              : " is the same file as the input " + in.what + " " + in.path) +
                         "; writing it would destroy the input, expected another output path");
    }
  }
}

std::string TerminalSafe(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  auto hex = [&out](unsigned char c) {
    static const char* const kDigits = "0123456789abcdef";
    out += "\\x";
    out += kDigits[c >> 4];
    out += kDigits[c & 0xf];
  };
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n;) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x80) {
      if (c < 0x20 || c == 0x7f)
        hex(c);
      else
        out += static_cast<char>(c);
      ++i;
      continue;
    }
    // Length of a well-formed UTF-8 sequence and the range of its second byte (no overlongs,
    // no surrogates, nothing above U+10FFFF).
    std::size_t len = 0;
    unsigned char lo = 0x80, hi = 0xbf;
    if (c >= 0xc2 && c <= 0xdf) {
      len = 2;
    } else if (c >= 0xe0 && c <= 0xef) {
      len = 3;
      if (c == 0xe0) lo = 0xa0;
      if (c == 0xed) hi = 0x9f;
    } else if (c >= 0xf0 && c <= 0xf4) {
      len = 4;
      if (c == 0xf0) lo = 0x90;
      if (c == 0xf4) hi = 0x8f;
    }
    bool ok = len > 0 && i + len <= n;
    for (std::size_t k = 1; ok && k < len; ++k) {
      const auto b = static_cast<unsigned char>(text[i + k]);
      ok = k == 1 ? b >= lo && b <= hi : (b & 0xc0) == 0x80;
    }
    const bool c1 = ok && c == 0xc2 && static_cast<unsigned char>(text[i + 1]) < 0xa0;
    if (!ok) {
      hex(c);
      ++i;
    } else if (c1) {
      hex(c);
      hex(static_cast<unsigned char>(text[i + 1]));
      i += 2;
    } else {
      out.append(text, i, len);
      i += len;
    }
  }
  return out;
}

// Collects what std::cerr gets and hands it on, through TerminalSafe, at each line end and each
// flush (std::cerr flushes after every <<, so a UTF-8 character is only split when the program
// itself cut it). Locked: std::cerr may be written from several threads (library logging).
class TerminalSafeStderr::Buffer : public std::streambuf {
 public:
  explicit Buffer(std::streambuf* sink) : sink_(sink) {}
  ~Buffer() override { Emit(); }

 protected:
  int_type overflow(int_type ch) override {
    if (traits_type::eq_int_type(ch, traits_type::eof())) return traits_type::not_eof(ch);
    const char c = traits_type::to_char_type(ch);
    return xsputn(&c, 1) == 1 ? ch : traits_type::eof();
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    const std::lock_guard<std::mutex> lock(mutex_);
    for (std::streamsize i = 0; i < n; ++i) {
      if (s[i] != '\n') {
        pending_ += s[i];
        continue;
      }
      Emit();
      if (traits_type::eq_int_type(sink_->sputc('\n'), traits_type::eof())) return i;
    }
    return n;
  }
  int sync() override {
    const std::lock_guard<std::mutex> lock(mutex_);
    Emit();
    return sink_->pubsync();
  }

 private:
  void Emit() {  // (mutex_ held, or the destructor)
    if (pending_.empty()) return;
    const std::string safe = TerminalSafe(pending_);
    pending_.clear();
    sink_->sputn(safe.data(), static_cast<std::streamsize>(safe.size()));
  }
  std::streambuf* sink_;
  std::string pending_;
  std::mutex mutex_;
};

TerminalSafeStderr::TerminalSafeStderr()
    : buffer_(std::make_unique<Buffer>(std::cerr.rdbuf())), original_(std::cerr.rdbuf()) {
  std::cerr.rdbuf(buffer_.get());
}

TerminalSafeStderr::~TerminalSafeStderr() {
  std::cerr.flush();
  std::cerr.rdbuf(original_);
}

void PrintJson(const nlohmann::json& j) { std::cout << util::JsonText(j) << std::flush; }

// ---- output levels ------------------------------------------------------------------------

namespace {

std::atomic<OutputLevel> g_output_level{OutputLevel::kNormal};

// Takes everything, keeps nothing (an ostream without a buffer would set badbit instead).
class NullBuffer : public std::streambuf {
 protected:
  int_type overflow(int_type ch) override { return traits_type::not_eof(ch); }
  std::streamsize xsputn(const char*, std::streamsize n) override { return n; }
};

std::ostream& Dropped() {
  static NullBuffer buffer;
  static std::ostream stream(&buffer);
  return stream;
}

void SetOutputLevel(OutputLevel level) {
  const OutputLevel other =
      level == OutputLevel::kQuiet ? OutputLevel::kVerbose : OutputLevel::kQuiet;
  if (g_output_level.load() == other)
    throw CLI::ValidationError("--quiet and --verbose",
                               "expected at most one of them (--quiet: errors only; --verbose: "
                               "more detail)");
  g_output_level = level;
}

}  // namespace

OutputLevel CurrentOutputLevel() { return g_output_level.load(); }

void AddOutputLevelFlags(CLI::App& app) {
  app.add_flag_callback(
         "--quiet", [] { SetOutputLevel(OutputLevel::kQuiet); },
         "Errors only: no progress bars, summaries, 'wrote' lines or warnings (a result asked "
         "for with --json still prints)")
      ->trigger_on_parse();
  app.add_flag_callback(
         "--verbose", [] { SetOutputLevel(OutputLevel::kVerbose); },
         "More detail on stderr: figure scripts' output, inputs with their SHA-256, time taken")
      ->trigger_on_parse();
  for (CLI::App* sub : app.get_subcommands({})) AddOutputLevelFlags(*sub);
}

ScopedOutputLevel::ScopedOutputLevel(OutputLevel level) : previous_(g_output_level.load()) {
  g_output_level = level;
}

ScopedOutputLevel::~ScopedOutputLevel() { g_output_level = previous_; }

std::ostream& Info() { return CurrentOutputLevel() == OutputLevel::kQuiet ? Dropped() : std::cout; }

std::ostream& Warn() { return CurrentOutputLevel() == OutputLevel::kQuiet ? Dropped() : std::cerr; }

std::ostream& Verbose() {
  return CurrentOutputLevel() == OutputLevel::kVerbose ? std::cerr : Dropped();
}

bool ShowProgress() { return CurrentOutputLevel() != OutputLevel::kQuiet; }

void PrintSummaryJson(const nlohmann::json& j) {
  if (CurrentOutputLevel() != OutputLevel::kQuiet) PrintJson(j);
}

void QuietFailure(const std::string& what) {
  if (CurrentOutputLevel() == OutputLevel::kQuiet) PrintError(what, /*usage=*/false);
}

void Outputs::ThrowIfError(const util::Status& s) const {
  if (!s.ok()) throw util::Error(Destinations(s.message()));
}

std::string Outputs::Check(util::Expected<std::string>&& staged) const {
  ThrowIfError(staged.status());
  return std::move(staged).value();
}

void WriteJsonFile(const std::string& path, const nlohmann::json& j) {
  if (j.is_object() && !j.contains("provenance")) {
    nlohmann::json with = j;
    with["provenance"] = util::ProvenanceJson(RunProvenance());
    util::ThrowIfError(util::WriteFileAtomic(path, util::JsonText(with)));
    return;
  }
  util::ThrowIfError(util::WriteFileAtomic(path, util::JsonText(j)));
}

std::string ShellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// ---- interrupts and child processes -------------------------------------------------------

namespace {

std::atomic<int> g_interrupt{0};  // the signal the watcher took, 0 = none
std::mutex g_child_mutex;         // spawning vs. the watcher stopping the child
pid_t g_child = 0;                // the running child (under g_child_mutex)
sigset_t g_handled;               // the signals the watcher takes
sigset_t g_original_mask;         // restored in children
bool g_installed = false;
std::atomic<int> g_message_fd{2};  // where the interruption line goes (RedirectedOutput)

const char* SignalName(int sig) {
  switch (sig) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    case SIGHUP:
      return "SIGHUP";
    default:
      return "a signal";
  }
}

bool IsInterruptSignal(int sig) { return sig == SIGINT || sig == SIGTERM || sig == SIGHUP; }

// Stops `pid` (SIGTERM, SIGKILL after 5 s) and reaps it.
void StopChild(pid_t pid) {
  ::kill(pid, SIGTERM);
  for (int i = 0; i < 500; ++i) {
    const pid_t r = ::waitpid(pid, nullptr, WNOHANG);
    if (r == pid || (r < 0 && errno != EINTR)) return;  // reaped (here or by RunProcess)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
}

[[noreturn]] void WatchSignals() {
  int sig = 0;
  while (::sigwait(&g_handled, &sig) != 0 || sig == 0) {
  }
  g_interrupt = sig;
  // A Ctrl-C reaches the child too: main() may already be reporting its Interrupted.
  if (!ClaimInterruptReport()) AwaitInterruptExit();
  {
    std::lock_guard<std::mutex> lock(g_child_mutex);  // no new child after this
    if (g_child > 0) StopChild(g_child);
  }
  util::RemoveRegisteredTemps();  // waits for a commit in progress
  const std::string msg =
      std::string("fgc: interrupted by ") + SignalName(sig) + "; unfinished outputs removed\n";
  (void)!::write(g_message_fd, msg.data(), msg.size());
  ::_exit(128 + sig);
}

}  // namespace

static std::atomic<bool> g_interrupt_reported{false};

bool ClaimInterruptReport() { return !g_interrupt_reported.exchange(true); }

void AwaitInterruptExit() {
  for (;;) ::pause();
}

Interrupted::Interrupted(int signal)
    : std::runtime_error(std::string("interrupted by ") + SignalName(signal)), signal_(signal) {}

void InstallInterruptHandling() {
  if (g_installed) return;
  g_installed = true;
  sigemptyset(&g_handled);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction old {};
    // A signal ignored by whoever started us (nohup, `cmd &` in a script) stays ignored.
    if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    sigaddset(&g_handled, sig);
  }
  ::pthread_sigmask(SIG_BLOCK, &g_handled, &g_original_mask);
  std::thread(WatchSignals).detach();  // threads made later inherit the blocked mask
}

namespace {

// posix_spawnp of argv with the signal mask fgc started with (none taken by the watcher), unless
// interrupted already; the new process becomes the running child the watcher stops when
// `running_child`. 0 or the errno.
int Spawn(char* const* argv, const posix_spawn_file_actions_t* fa, bool running_child, pid_t* pid) {
  posix_spawnattr_t at;
  posix_spawnattr_init(&at);
  if (g_installed) {  // the child gets the signal mask fgc started with
    posix_spawnattr_setsigmask(&at, &g_original_mask);
    posix_spawnattr_setsigdefault(&at, &g_handled);
    posix_spawnattr_setflags(&at, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  }
  int err = 0;
  {
    std::lock_guard<std::mutex> lock(g_child_mutex);
    if (g_interrupt) AwaitInterruptExit();
    err = ::posix_spawnp(pid, argv[0], fa, &at, argv, ::environ);
    if (err == 0 && running_child) g_child = *pid;
  }
  posix_spawnattr_destroy(&at);
  return err;
}

void SetRunningChild(pid_t pid) {
  std::lock_guard<std::mutex> lock(g_child_mutex);
  if (g_interrupt) AwaitInterruptExit();
  g_child = pid;
}

// Waits for `pid` (reaped by the watcher: interrupted) into res->exit_code / res->signal; throws
// Interrupted as RunProcess does.
void WaitForChild(pid_t pid, ProcessResult* res) {
  int status = 0;
  pid_t r;
  while ((r = ::waitpid(pid, &status, 0)) < 0 && errno == EINTR) {
  }
  {
    std::lock_guard<std::mutex> lock(g_child_mutex);
    if (g_child == pid) g_child = 0;
  }
  if (g_interrupt || r != pid) AwaitInterruptExit();  // (the watcher reaped it)
  if (WIFEXITED(status)) res->exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) res->signal = WTERMSIG(status);
  if (IsInterruptSignal(res->signal)) throw Interrupted(res->signal);
  if (res->exit_code > 128 && IsInterruptSignal(res->exit_code - 128))
    throw Interrupted(res->exit_code - 128);
}

}  // namespace

ProcessResult RunProcess(const std::vector<std::string>& argv, const std::string& log_path) {
  ProcessResult res;
  std::vector<char*> cargv;
  for (const std::string& a : argv) cargv.push_back(const_cast<char*>(a.c_str()));
  cargv.push_back(nullptr);
  int pipe_fd[2] = {-1, -1};
  if (log_path.empty() && ::pipe2(pipe_fd, O_CLOEXEC) != 0)
    throw util::Error(argv[0] + ": cannot create a pipe: " + std::strerror(errno));
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  if (log_path.empty()) {
    posix_spawn_file_actions_adddup2(&fa, pipe_fd[1], 1);
    posix_spawn_file_actions_adddup2(&fa, pipe_fd[1], 2);
  } else {
    posix_spawn_file_actions_addopen(&fa, 1, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0666);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
  }
  pid_t pid = 0;
  const int err = Spawn(cargv.data(), &fa, /*running_child=*/true, &pid);
  posix_spawn_file_actions_destroy(&fa);
  if (pipe_fd[1] >= 0) ::close(pipe_fd[1]);
  if (err != 0) {
    if (pipe_fd[0] >= 0) ::close(pipe_fd[0]);
    throw util::Error("cannot run " + argv[0] + ": " + std::strerror(err));
  }
  if (pipe_fd[0] >= 0) {
    char buf[4096];
    for (;;) {
      const ssize_t n = ::read(pipe_fd[0], buf, sizeof buf);
      if (n > 0) res.output.append(buf, static_cast<std::size_t>(n));
      if (n == 0 || (n < 0 && errno != EINTR)) break;
    }
    ::close(pipe_fd[0]);
  }
  WaitForChild(pid, &res);
  return res;
}

// ---- one python3 for many figures -----------------------------------------------------------

namespace {

SharedFigureProcess* g_shared_figures = nullptr;  // (main thread only)

// `fd` moved above 3 (close-on-exec), so the child's dup2 onto 0..3 never meets itself.
int AboveThree(int fd) {
  if (fd > 3) return fd;
  const int high = ::fcntl(fd, F_DUPFD_CLOEXEC, 4);
  ::close(fd);
  return high;
}

void CloseFd(int* fd) {
  if (*fd >= 0) ::close(*fd);
  *fd = -1;
}

// Appends what `fd` has to `out`; false at end of file (or an error).
bool ReadSome(int fd, std::string* out) {
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n > 0) {
      out->append(buf, static_cast<std::size_t>(n));
      return true;
    }
    if (n < 0 && errno == EINTR) continue;
    return false;
  }
}

}  // namespace

SharedFigureProcess::SharedFigureProcess() {
  FGC_CHECK(g_shared_figures == nullptr, "one SharedFigureProcess at a time");
  g_shared_figures = this;
}

SharedFigureProcess::~SharedFigureProcess() {
  g_shared_figures = nullptr;
  if (pid_ > 0) {
    try {
      Stop();
    } catch (const std::exception&) {  // (an interruption: the watcher is exiting)
    }
  }
}

void SharedFigureProcess::Start(const std::string& python, const std::string& driver) {
  int jobs[2], answers[2], output[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, jobs) != 0)
    throw util::Error(python + ": cannot create a socket pair: " + std::strerror(errno));
  if (::pipe2(answers, O_CLOEXEC) != 0 || ::pipe2(output, O_CLOEXEC) != 0)
    throw util::Error(python + ": cannot create a pipe: " + std::strerror(errno));
  for (int* fd : {&jobs[0], &jobs[1], &answers[0], &answers[1], &output[0], &output[1]})
    *fd = AboveThree(*fd);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, jobs[1], 0);
  posix_spawn_file_actions_adddup2(&fa, output[1], 1);
  posix_spawn_file_actions_adddup2(&fa, output[1], 2);
  posix_spawn_file_actions_adddup2(&fa, answers[1], 3);
  std::vector<std::string> argv = {python, driver, "--serve"};
  std::vector<char*> cargv;
  for (const std::string& a : argv) cargv.push_back(const_cast<char*>(a.c_str()));
  cargv.push_back(nullptr);
  pid_t pid = 0;
  const int err = Spawn(cargv.data(), &fa, /*running_child=*/false, &pid);
  posix_spawn_file_actions_destroy(&fa);
  ::close(jobs[1]);
  ::close(answers[1]);
  ::close(output[1]);
  if (err != 0) {
    ::close(jobs[0]);
    ::close(answers[0]);
    ::close(output[0]);
    throw util::Error("cannot run " + python + ": " + std::strerror(err));
  }
  pid_ = pid;
  jobs_fd_ = jobs[0];
  answers_fd_ = answers[0];
  output_fd_ = output[0];
}

ProcessResult SharedFigureProcess::Stop() {
  ProcessResult res;
  CloseFd(&jobs_fd_);  // end of its jobs: it exits
  CloseFd(&answers_fd_);
  while (output_fd_ >= 0 && ReadSome(output_fd_, &res.output)) {
  }
  CloseFd(&output_fd_);
  const pid_t pid = pid_;
  pid_ = 0;
  WaitForChild(pid, &res);
  return res;
}

ProcessResult SharedFigureProcess::Run(const std::string& python, const std::string& driver,
                                       const std::string& script_path,
                                       const std::vector<std::string>& args) {
  if (pid_ <= 0) Start(python, driver);
  nlohmann::json request = {{"script", script_path}, {"args", args}};
  if (!DefaultFigureFormat()) request["figure_format"] = JoinedFigureFormats();
  const std::string job = request.dump() + "\n";
  SetRunningChild(pid_);  // the watcher stops it while it draws
  // A server that has exited already shows as the end of its answers (no SIGPIPE here).
  for (std::size_t sent = 0; sent < job.size();) {
    const ssize_t n = ::send(jobs_fd_, job.data() + sent, job.size() - sent, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    sent += static_cast<std::size_t>(n);
  }
  std::string answer, output;
  bool answered = false, open = true, output_open = true;
  while (open && !answered) {
    pollfd fds[2] = {{answers_fd_, POLLIN, 0}, {output_open ? output_fd_ : -1, POLLIN, 0}};
    if (::poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    if (fds[1].revents & (POLLIN | POLLHUP)) output_open = ReadSome(output_fd_, &output);
    if (fds[0].revents & (POLLIN | POLLHUP)) {
      open = ReadSome(answers_fd_, &answer);
      answered = answer.find('\n') != std::string::npos;
    }
  }
  if (!answered) {  // it exited: that is this figure's process
    ProcessResult res = Stop();
    res.output = output + res.output;
    return res;
  }
  SetRunningChild(0);
  const nlohmann::json a = nlohmann::json::parse(answer, nullptr, /*allow_exceptions=*/false);
  ProcessResult res;
  res.exit_code = a.is_object() ? a.value("status", 1) : 1;
  res.output = output + (a.is_object() ? a.value("output", std::string()) : answer);
  return res;
}

namespace {

// The last non-empty line of a script's output, printable, at most 300 characters.
std::string LastLine(const std::string& text) {
  std::size_t end = text.size();
  while (end > 0) {
    const std::size_t begin = text.rfind('\n', end - 1);
    const std::size_t b = begin == std::string::npos ? 0 : begin + 1;
    std::string line = text.substr(b, end - b);
    std::string clean;
    for (char c : line) clean += (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) ? ' ' : c;
    const auto first = clean.find_first_not_of(' ');
    if (first != std::string::npos) {
      clean = clean.substr(first, clean.find_last_not_of(' ') - first + 1);
      return clean.size() > 300 ? clean.substr(0, 300) + "..." : clean;
    }
    if (b == 0) break;
    end = b - 1;
  }
  return "";
}

}  // namespace

void RunPython(const std::string& script_path, const std::vector<std::string>& args,
               const std::string& figure, const std::string& hint) {
  // Debian's interpreter has python3-matplotlib; a pyenv/venv python3 first on
  // PATH may not, so prefer /usr/bin/python3 when it exists.
  const char* env = std::getenv("FGC_PYTHON");
  std::string python =
      env ? env : (::access("/usr/bin/python3", X_OK) == 0 ? "/usr/bin/python3" : "python3");
  const std::string driver =
      (std::filesystem::path(script_path).parent_path() / "render_all.py").string();
  const std::string script = std::filesystem::path(script_path).filename().string();
  ProcessResult r;
  try {
    if (g_shared_figures) {
      r = g_shared_figures->Run(python, driver, script_path, args);
    } else {
      // The formats go to render_all.py only when chosen, so a default run's command is as before.
      std::vector<std::string> argv = {python, driver};
      if (!DefaultFigureFormat())
        argv.insert(argv.end(), {"--figure-format", JoinedFigureFormats()});
      argv.push_back(script_path);
      argv.insert(argv.end(), args.begin(), args.end());
      r = RunProcess(argv);
    }
  } catch (const util::Error& e) {
    throw util::Error("figure " + figure + ": " + e.what() + hint);
  }
  const char* verbose = std::getenv("FGC_VERBOSE");
  if (CurrentOutputLevel() == OutputLevel::kVerbose || (verbose && std::string(verbose) == "1"))
    std::cerr << r.output << std::flush;
  if (r.exit_code == 0) return;
  std::string why = LastLine(r.output);
  if (why.empty())
    why = r.signal ? "killed by signal " + std::to_string(r.signal)
                   : "exit status " + std::to_string(r.exit_code);
  throw util::Error("figure " + figure + ": " + script + " failed: " + why +
                    " (--verbose shows its output)" + hint);
}

RedirectedOutput::RedirectedOutput(const std::string& log_path) {
  const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) throw util::Error(log_path + ": cannot write: " + std::strerror(errno));
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  saved_out_ = ::fcntl(1, F_DUPFD_CLOEXEC, 4);
  saved_err_ = ::fcntl(2, F_DUPFD_CLOEXEC, 4);
  g_message_fd = saved_err_;
  ::dup2(fd, 1);
  ::dup2(fd, 2);
  ::close(fd);
}

RedirectedOutput::~RedirectedOutput() {
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  ::dup2(saved_out_, 1);
  ::dup2(saved_err_, 2);
  g_message_fd = 2;
  ::close(saved_out_);
  ::close(saved_err_);
}

void ThrowIfInvalidOptions(const util::Status& status, std::initializer_list<FieldFlag> flags) {
  if (status.ok()) return;
  const std::string& m = status.message();
  const FieldFlag* best = nullptr;
  std::size_t best_len = 0;
  for (const FieldFlag& f : flags) {
    const std::size_t n = std::strlen(f.field);
    if (n > best_len && m.compare(0, n, f.field) == 0 && (m[n] == ':' || m[n] == '.')) {
      best = &f;
      best_len = n;
    }
  }
  if (!best) throw UsageError(m);
  const std::size_t colon = m.find(':');
  throw UsageError(std::string(best->flag) + m.substr(colon) + " (option " + m.substr(0, colon) +
                   ")");
}

}  // namespace fgc::cli
