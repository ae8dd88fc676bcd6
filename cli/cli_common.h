#pragma once
// Helpers shared by the subcommands: default data paths, flag-value parsing
// with errors that name the flag, JSON output.

#include <array>
#include <initializer_list>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <streambuf>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "fgc/model/robot_model.h"
#include "fgc/util/atomic_file.h"
#include "fgc/util/provenance.h"
#include "fgc/util/status.h"

namespace fgc::cli {

// Root of the bundled data (robots/, scenes/, experiments/, samples/): $FGC_DATA_DIR, else
// share/fgc relative to the program (util::ShareDir()).
std::string DataDir();
// The folder holding plots/*.py: $FGC_SCRIPTS_DIR, else share/fgc relative to the program.
std::string ScriptsDir();
// DataDir()/robots/ef1.yaml.
std::string DefaultRobotPath();
// model::LoadRobot or util::Error; the file is recorded as an input of the run (RecordInput).
model::RobotModel LoadRobotFile(const std::string& path);

// Provenance of this run (util/provenance.h): the command line, set once by main(), and every
// input file: those named by flags checked with InputFile() and the bundled defaults used.
// JSON reports (WriteJsonFile, the calibration reports) and fitted robot files record it.
void RecordCommandLine(int argc, char** argv);
void RecordInput(const std::string& path);
// The record with each input's SHA-256 (each file hashed once per run).
util::Provenance RunProvenance();
// A command run inside this process (the demo's steps): its own command line and inputs while
// it lives, the previous record again afterwards.
class ScopedRunRecord {
 public:
  ScopedRunRecord(int argc, char** argv);
  ~ScopedRunRecord();
  ScopedRunRecord(const ScopedRunRecord&) = delete;
  ScopedRunRecord& operator=(const ScopedRunRecord&) = delete;

 private:
  std::vector<std::string> command_line_, inputs_;
};

// An Options::Validate() failure as a command-line error (UsageError, exit 2) naming the flag
// that set the field: with {"num_cases", "--cases"}, "num_cases: expected an integer >= 1, got 0"
// becomes "--cases: expected an integer >= 1, got 0 (option num_cases)" (the rule and the value
// are in the field's SI unit, which the field name states: --range-deg reports rad). The longest
// matching field wins ("identify.max_iterations" before "identify"); an unmapped field keeps its
// name. No-op when `status` is ok.
struct FieldFlag {
  const char* field;
  const char* flag;
};
void ThrowIfInvalidOptions(const util::Status& status, std::initializer_list<FieldFlag> flags = {});

// "X,Y,Z" -> 3 numbers; UsageError "--flag: expected X,Y,Z ..." otherwise.
std::array<double, 3> ParseVec3Flag(const std::string& flag, const std::string& value);
std::vector<double> ParseListFlag(const std::string& flag, const std::string& value,
                                  std::size_t expected_count = 0);
std::vector<std::string> ParseNamesFlag(const std::string& flag, const std::string& value);
// Tag ids "0,1,4-7" (integers >= 0, ranges of at most 1001 ids); UsageError naming the flag.
std::vector<int> ParseIdsFlag(const std::string& flag, const std::string& value);

// A file or folder named on the command line (or by an input file), and what named it, for
// messages: "--out", "video" (a positional), "robot (the experiment's robot:)". An empty
// path (flag not given) is skipped.
struct PathArg {
  std::string what;
  std::string path;
};
// UsageError (exit 2) naming both when an output is the same file or folder as an input, so
// writing it would destroy the input: the same path, a ./ or ../ variant, a symlink (either way)
// or a hard link (stat(): same st_dev and st_ino). Call it before anything is written. Only path
// identity: an output *inside* an input folder is not checked. Inputs that do not exist are
// skipped (their own error follows).
void CheckOutputsAreNotInputs(const std::vector<PathArg>& inputs,
                              const std::vector<PathArg>& outputs);

// CLI11 check for a flag (or positional) that names a CSV or YAML input: a path that exists but
// is not a regular file (/dev/zero, /dev/urandom, a folder, a FIFO) or is over the input's size
// limit (util::kMaxCsvStreamBytes, kMaxCsvTableBytes or kMaxYamlBytes; FGC_MAX_INPUT_BYTES
// replaces them) is a usage error (exit 2) while the flags are parsed, before anything is read:
// "--robot: /dev/zero: not a regular file (a character device); expected a robot file (YAML)".
// A missing file passes: the command reports it in its own words.
enum class InputKind { kCsvStream, kCsvTable, kYaml };
CLI::Validator InputFile(InputKind kind, const std::string& what);

// The outputs of one command (util::OutputSet) for the CLI edge: the same staging, but a failure
// throws util::Error (exit 1) naming the destinations, never the temporaries, so commands stay
// short. See util::OutputSet for what each call checks.
class Outputs {
 public:
  std::string File(const std::string& path) { return Check(set_.File(path)); }
  std::string Folder(const std::string& dir, bool replace = false) {
    return Check(set_.Folder(dir, replace));
  }
  void Discard(const std::string& path) { set_.Discard(path); }
  std::string Destinations(std::string text) const { return set_.Destinations(std::move(text)); }
  // Throws util::Error with Destinations(s.message()) when !s.ok().
  void ThrowIfError(const util::Status& s) const;
  // Runs `write()`; a util::Error from it is rethrown with Destinations(message).
  template <class F>
  void Writing(F&& write) const {
    try {
      write();
    } catch (const util::Error& e) {
      throw util::Error(Destinations(e.what()));
    }
  }
  void Commit() { ThrowIfError(set_.Commit()); }

 private:
  std::string Check(util::Expected<std::string>&& staged) const;
  util::OutputSet set_;
};

// ---- figure formats ----
// --figure-format png|pdf|svg, or a comma list ("png,pdf"; default png): every figure the
// command draws, FOO.png, is written as FOO.<format> for each listed format. A bad value is a
// usage error (exit 2) naming the flag. One setting per run (the demo's steps share it).
void AddFigureFormatFlag(CLI::App* sub);
// The chosen formats, in the order given, duplicates dropped ({"png"} by default).
const std::vector<std::string>& FigureFormats();
// They joined by commas ("png", "pdf,svg"), for messages.
std::string JoinedFigureFormats();
// A figure named by a flag (--plot PATH): stages PATH with its extension replaced by each chosen
// format (only PATH itself with the default) and returns one staged temporary to pass to the
// script; the script's style.save() writes each format beside it by extension.
std::string FigureFile(Outputs& outputs, const std::string& path);

// ---- output levels: --quiet / --verbose (docs/developing.md "Output levels") ----------------
// What a command prints besides its errors. stdout carries the result a user asked to be printed
// (--json, or the answer of a command that writes no file: leg-solve, sag, distribute, validate
// without --out) at every level. --quiet drops everything else: progress bars, "wrote ..." and
// summary lines, notes and warnings; errors (PrintError) always show. --verbose adds detail on
// stderr (figure scripts' output, the run's inputs with their SHA-256, the time taken). Files
// and exit codes never depend on the level.
enum class OutputLevel { kQuiet, kNormal, kVerbose };
OutputLevel CurrentOutputLevel();
// Adds --quiet and --verbose to `app` and every subcommand below it (nested ones included), so
// either may follow any word of the command line. Both given: a CLI::ParseError (exit 2) as
// soon as the second is parsed, before the subcommand's own checks.
void AddOutputLevelFlags(CLI::App& app);
// The level while alive (the demo's in-process steps run at kNormal: their logs are files, and
// files do not depend on the level), the previous one again afterwards.
class ScopedOutputLevel {
 public:
  explicit ScopedOutputLevel(OutputLevel level);
  ~ScopedOutputLevel();
  ScopedOutputLevel(const ScopedOutputLevel&) = delete;
  ScopedOutputLevel& operator=(const ScopedOutputLevel&) = delete;

 private:
  OutputLevel previous_;
};
// The one printer of everything but results and errors; each is a stream that drops what it is
// given when the level is below its own.
std::ostream& Info();     // stdout: "wrote ...", summaries of written files (not with --quiet)
std::ostream& Warn();     // stderr: warnings and notes (not with --quiet)
std::ostream& Verbose();  // stderr: extra detail (only with --verbose)
// Whether progress bars may show (not with --quiet; util::Progress still needs a terminal):
// the value for the library's Options::progress fields and util::Progress::set_enabled.
bool ShowProgress();
// A summary of written files as JSON on stdout (PrintJson), not with --quiet.
void PrintSummaryJson(const nlohmann::json& j);
// A run that ends with exit 1 without an exception (no convergence, a failed acceptance) says why
// in its own summary lines, which --quiet drops: with --quiet, the error line "fgc: error: <what>"
// instead (PrintError); nothing at the other levels.
void QuietFailure(const std::string& what);

// Pretty JSON to stdout (with a trailing newline).
void PrintJson(const nlohmann::json& j);
// JSON to a file, atomically.
// Adds the run's "provenance" object to an object that has none.
void WriteJsonFile(const std::string& path, const nlohmann::json& j);

// Text that is safe to show on a terminal: control bytes (< 0x20, line ends included, and 0x7f),
// UTF-8-encoded C1 controls (U+0080..U+009F) and bytes that are not valid UTF-8 become \xNN, so
// an escape sequence from a data file (ESC [2J, an OSC title) is shown, not executed. Valid
// printable UTF-8 stays as is.
std::string TerminalSafe(const std::string& text);

// While alive, everything written to std::cerr passes through TerminalSafe line by line (the
// line ends themselves kept): errors, warnings and reports that quote file contents. main()
// makes one; the destructor writes what is pending and restores std::cerr.
class TerminalSafeStderr {
 public:
  TerminalSafeStderr();
  ~TerminalSafeStderr();
  TerminalSafeStderr(const TerminalSafeStderr&) = delete;
  TerminalSafeStderr& operator=(const TerminalSafeStderr&) = delete;

 private:
  class Buffer;
  std::unique_ptr<Buffer> buffer_;
  std::streambuf* original_ = nullptr;
};

// Quotes one argument for /bin/sh (single quotes; embedded ' handled).
std::string ShellQuote(const std::string& s);

// ---- interrupts and child processes ----
// SIGINT, SIGTERM and SIGHUP (those not ignored when fgc started) are taken by a watcher
// thread: it stops the running child process (RunProcess), removes every registered temporary
// (util::RemoveRegisteredTemps: staged outputs, TempPathFor files), prints
// "fgc: interrupted by SIGINT; unfinished outputs removed" and exits 128 + signal (130, 143,
// 129). Call first thing in main(), before any thread exists.
void InstallInterruptHandling();

// Exactly one line reports an interruption: the signal watcher and main()'s Interrupted handler
// race when a Ctrl-C reaches fgc and its child at once. The first caller gets true and reports;
// the other gets false and must write nothing more: AwaitInterruptExit() (never returns; the
// reporter exits the process).
bool ClaimInterruptReport();
[[noreturn]] void AwaitInterruptExit();

// A child stopped by SIGINT/SIGTERM/SIGHUP (or exiting 130/143/129): the run stops; main()
// exits 128 + signal() after the stack unwound (staged outputs removed).
class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(int signal);
  int signal() const { return signal_; }

 private:
  int signal_;
};

struct ProcessResult {
  int exit_code = -1;  // when it exited
  int signal = 0;      // when a signal ended it
  std::string output;  // stdout + stderr, when captured
};

// Runs argv (argv[0] looked up in PATH) and waits for it. Its stdout and stderr go to
// `log_path` when given, else they are captured into the result. Throws Interrupted when the
// child was stopped by SIGINT/SIGTERM/SIGHUP or exited 128 + one of them; util::Error when it
// cannot be started.
ProcessResult RunProcess(const std::vector<std::string>& argv, const std::string& log_path = "");

// Runs python3 ($FGC_PYTHON, else /usr/bin/python3, else python3 on PATH) on a plotting
// script that makes `figure` (the name shown in messages). Its output is captured and shown
// with --verbose (or FGC_VERBOSE=1). Throws util::Error "figure <figure>: <script> failed: <last
// line of its output>" + `hint` when the script fails (missing matplotlib, unwritable file, ...),
// and Interrupted as RunProcess. The script runs through scripts/plots/render_all.py (beside it),
// the one entry of every figure: `python3 render_all.py SCRIPT ARGS...`, or a job for the
// SharedFigureProcess when one is alive.
void RunPython(const std::string& script_path, const std::vector<std::string>& args,
               const std::string& figure, const std::string& hint = "");

// While alive, RunPython draws every figure in one python3 process (render_all.py --serve, started
// at the first figure, jobs in on its stdin, answers out on its descriptor 3) instead of one
// process per figure: the interpreter and matplotlib load once (`fgc demo`: 10 figures). Messages,
// FGC_VERBOSE and interruption are as with one process per figure: the server is the running
// child while it draws. An interpreter that exits instead of answering (a stand-in FGC_PYTHON)
// is that figure's process: its exit status and output count, the next figure starts a new one.
// One at a time, on the main thread.
class SharedFigureProcess {
 public:
  SharedFigureProcess();
  ~SharedFigureProcess();  // closes the server's stdin and waits for it
  SharedFigureProcess(const SharedFigureProcess&) = delete;
  SharedFigureProcess& operator=(const SharedFigureProcess&) = delete;

  // One figure: `python` runs `driver` --serve (started when not running); the answer as a
  // ProcessResult. Throws as RunProcess.
  ProcessResult Run(const std::string& python, const std::string& driver,
                    const std::string& script_path, const std::vector<std::string>& args);

 private:
  void Start(const std::string& python, const std::string& driver);
  ProcessResult Stop();  // closes its stdin, reads what is left, waits for it
  int pid_ = 0;
  int jobs_fd_ = -1, answers_fd_ = -1, output_fd_ = -1;
};

// While alive, this process's stdout and stderr (descriptors 1 and 2: std::cout, std::cerr and
// C stdio alike) go to `log_path`, as those of a child started with RunProcess(argv, log_path)
// would (not a terminal, so no progress bars); the interruption line still reaches the original
// stderr. util::Error when the log cannot be opened.
class RedirectedOutput {
 public:
  explicit RedirectedOutput(const std::string& log_path);
  ~RedirectedOutput();  // flushes and restores descriptors 1 and 2
  RedirectedOutput(const RedirectedOutput&) = delete;
  RedirectedOutput& operator=(const RedirectedOutput&) = delete;

 private:
  int saved_out_ = -1, saved_err_ = -1;
};

}  // namespace fgc::cli
