// --quiet / --verbose on every fgc subcommand (issue 14 part 8; docs/developing.md "Output
// levels"): the subcommands are read from the built fgc's own --help, so a new one is covered
// without editing this file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "tests/cli_runner.h"

namespace {

namespace fs = std::filesystem;
using fgc::cli_test::CliResult;
using fgc::cli_test::ReadFileText;

// fgc <args> (inside a TEST body, Run would name testing::Test::Run).
CliResult Fgc(const std::string& args, int timeout_s = 0) {
  return fgc::cli_test::Run(args, timeout_s);
}

// The names listed under "Subcommands:" in a CLI11 help text: lines of two spaces and a name,
// up to the blank line that ends the section (descriptions continue on deeper-indented lines).
std::vector<std::string> SubcommandsInHelp(const std::string& help) {
  std::vector<std::string> names;
  std::istringstream in(help);
  std::string line;
  bool in_section = false;
  while (std::getline(in, line)) {
    if (!in_section) {
      in_section = line == "Subcommands:" || line == "SUBCOMMANDS:";
      continue;
    }
    if (line.empty()) break;
    if (line.size() > 2 && line[0] == ' ' && line[1] == ' ' && line[2] != ' ')
      names.push_back(line.substr(2, line.find(' ', 2) - 2));
  }
  return names;
}

// Every subcommand path ("compensate", "analyse attitude", ...), nested ones included, and the
// parents of nested ones ("analyse").
std::vector<std::string> AllSubcommands(const std::string& prefix = "") {
  std::vector<std::string> all;
  const CliResult help = Fgc(prefix + " --help");
  EXPECT_EQ(help.code, 0) << prefix << ": " << help.all();
  for (const std::string& name : SubcommandsInHelp(help.out)) {
    const std::string path = prefix.empty() ? name : prefix + " " + name;
    all.push_back(path);
    for (const std::string& nested : AllSubcommands(path)) all.push_back(nested);
  }
  return all;
}

fs::path Scratch(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("fgc_output_levels." + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string Q(const fs::path& p) { return "'" + p.string() + "'"; }

TEST(OutputLevels, HelpParserFindsTheSubcommandsOfAKnownHelpText) {
  // A CLI11-shaped help text written by hand: two names, a wrapped description, the footer.
  const std::string help =
      "fgc\nUsage: fgc [OPTIONS] SUBCOMMAND\n\nOptions:\n  -h,--help   Print this help\n\n"
      "Subcommands:\n  leg-solve                   Solve one leg\n"
      "  a-very-long-subcommand-name-here\n                              Its description\n"
      "                              continued\n  sag                         Sag\n\n"
      "Example:\n  fgc sag --nominal\n";
  EXPECT_EQ(SubcommandsInHelp(help),
            (std::vector<std::string>{"leg-solve", "a-very-long-subcommand-name-here", "sag"}));
}

// Both flags are registered on every (nested) subcommand: given together they reach the check,
// which rejects them with exit 2 before the subcommand's own required flags are looked at. The
// help of each lists both.
TEST(OutputLevels, EverySubcommandAcceptsQuietAndVerbose) {
  const std::vector<std::string> subs = AllSubcommands();
  const std::set<std::string> found(subs.begin(), subs.end());
  // The list comes from the app; these few prove the walk reached the top level, a nested
  // subcommand and the demo.
  for (const char* expected :
       {"compensate", "analyse", "analyse attitude", "analyse track", "demo"})
    EXPECT_EQ(found.count(expected), 1u) << expected;
  EXPECT_GE(subs.size(), 20u);
  for (const std::string& sub : subs) {
    SCOPED_TRACE(sub);
    const CliResult help = Fgc(sub + " --help");
    ASSERT_EQ(help.code, 0) << help.all();
    EXPECT_NE(help.out.find("--quiet"), std::string::npos) << help.out;
    EXPECT_NE(help.out.find("--verbose"), std::string::npos) << help.out;
    for (const char* flags : {"--quiet --verbose", "--verbose --quiet"}) {
      const CliResult r = Fgc(sub + " " + flags, 60);
      EXPECT_EQ(r.code, 2) << r.all();
      EXPECT_EQ(r.out, "");
      EXPECT_NE(r.err.find("--quiet and --verbose: expected at most one of them"),
                std::string::npos)
          << r.err;
    }
  }
  // On the parent of a nested subcommand and on the subcommand itself.
  const CliResult split = Fgc("analyse --quiet attitude --verbose");
  EXPECT_EQ(split.code, 2) << split.all();
  EXPECT_NE(split.err.find("--quiet and --verbose"), std::string::npos) << split.err;
}

// --quiet: nothing on stdout or stderr on success, the same file; on bad input the same error
// line and exit code as without it. --verbose: more (the inputs' hashes, the time taken), the
// same file.
TEST(OutputLevels, QuietIsSilentVerboseSaysMoreFilesAndExitCodesAreTheSame) {
  const fs::path d = Scratch("compensate");
  const std::string base = "compensate --gait ambling --period 8 --format c-header --out ";
  const CliResult normal = Fgc(base + Q(d / "normal.h"));
  ASSERT_EQ(normal.code, 0) << normal.all();
  EXPECT_NE(normal.out.find("wrote " + (d / "normal.h").string()), std::string::npos);

  const CliResult quiet = Fgc(base + Q(d / "quiet.h") + " --quiet");
  ASSERT_EQ(quiet.code, 0) << quiet.all();
  EXPECT_EQ(quiet.out, "");
  EXPECT_EQ(quiet.err, "");

  const CliResult verbose = Fgc(base + Q(d / "verbose.h") + " --verbose");
  ASSERT_EQ(verbose.code, 0) << verbose.all();
  std::string expected_out = normal.out;  // the same "wrote" line, for its own file
  expected_out.replace(expected_out.find("normal.h"), 8, "verbose.h");
  EXPECT_EQ(verbose.out, expected_out);
  EXPECT_GT(verbose.all().size(), normal.all().size());
  // The robot file read, with its SHA-256 as the firmware header records it.
  const std::string header = ReadFileText(d / "verbose.h");
  const std::string key = "FGC_ROBOT_FILE_SHA256 \"";
  const std::size_t at = header.find(key);
  ASSERT_NE(at, std::string::npos) << header.substr(0, 2000);
  const std::string sha = header.substr(at + key.size(), 64);
  EXPECT_NE(verbose.err.find("fgc compensate: input "), std::string::npos) << verbose.err;
  EXPECT_NE(verbose.err.find("sha256 " + sha), std::string::npos) << verbose.err;
  EXPECT_NE(verbose.err.find("fgc compensate: exit 0 after "), std::string::npos) << verbose.err;

  // The level is not written anywhere: the three headers are the same bytes.
  EXPECT_EQ(ReadFileText(d / "quiet.h"), ReadFileText(d / "normal.h"));
  EXPECT_EQ(ReadFileText(d / "verbose.h"), ReadFileText(d / "normal.h"));

  // Bad input (exit 1) and a bad flag value (exit 2): the same error at every level.
  for (const std::string& bad :
       {"compensate --robot " + Q(d / "missing.yaml") + " --out " + Q(d / "x.h"),
        "compensate --period -1 --out " + Q(d / "x.h")}) {
    SCOPED_TRACE(bad);
    const CliResult n = Fgc(bad);
    const CliResult q = Fgc(bad + " --quiet");
    const CliResult v = Fgc(bad + " --verbose");
    EXPECT_NE(n.code, 0);
    EXPECT_EQ(q.code, n.code);
    EXPECT_EQ(v.code, n.code);
    EXPECT_NE(n.err.find("fgc: error: "), std::string::npos) << n.err;
    EXPECT_EQ(q.err, n.err);
    EXPECT_EQ(q.out, "");
    EXPECT_EQ(v.err.substr(0, n.err.size()), n.err);
    EXPECT_FALSE(fs::exists(d / "x.h"));
  }
}

// A nested subcommand whose default run prints a JSON summary, per-file reports and default
// warnings: --quiet silences all of it, the files are the same.
TEST(OutputLevels, QuietAnalyseTrackPrintsNothing) {
  const std::string data = FGC_TEST_DATA_DIR;
  const fs::path d = Scratch("track");
  const std::string base = "analyse track --fgc '" + data + "/samples/dltdv/data_10xypts.csv' " +
                           "--no-fgc '" + data + "/samples/dltdv/data_03_1xypts.csv' --fps 60 " +
                           "--no-plot --out ";
  const CliResult normal = Fgc(base + Q(d / "normal"));
  ASSERT_EQ(normal.code, 0) << normal.all();
  EXPECT_NE(normal.out, "");
  EXPECT_NE(normal.err.find("warning: analyse track: --mm-per-px not given"), std::string::npos)
      << normal.err;
  const CliResult quiet = Fgc(base + Q(d / "quiet") + " --quiet");
  ASSERT_EQ(quiet.code, 0) << quiet.all();
  EXPECT_EQ(quiet.out, "");
  EXPECT_EQ(quiet.err, "");
  for (const char* f : {"track_series.csv", "track_bands.csv"})
    EXPECT_EQ(ReadFileText(d / "quiet" / f), ReadFileText(d / "normal" / f)) << f;
}

// A result asked for on stdout (--json, or a command that writes no file) is not "info": it
// prints at every level.
TEST(OutputLevels, QuietKeepsAResultAskedForOnStdout) {
  const std::string cmd = "leg-solve --leg RF --target 0.115,-0.090,-0.030 --force 0,0,-2.3608";
  for (const std::string& extra : {std::string(""), std::string(" --json")}) {
    const CliResult normal = Fgc(cmd + extra);
    const CliResult quiet = Fgc(cmd + extra + " --quiet");
    ASSERT_EQ(normal.code, 0) << normal.all();
    EXPECT_EQ(quiet.code, 0);
    EXPECT_NE(normal.out, "");
    EXPECT_EQ(quiet.out, normal.out);
    EXPECT_EQ(quiet.err, "");
  }
}

}  // namespace
