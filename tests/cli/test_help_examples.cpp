// The help is the manual: every subcommand has a --help with an example, and
// every example in the help runs as written (from a folder that has the
// repository's data/). An example may use another one's outputs (track uses
// synth's clip.mp4), so failures get a second pass after all others ran.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "../cli_runner.h"

namespace {
namespace fs = std::filesystem;
using fgc::cli_test::CliResult;
namespace cli_test = fgc::cli_test;

std::vector<std::string> Lines(const std::string& s) {
  std::vector<std::string> v;
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);) v.push_back(l);
  return v;
}

// Subcommand names in the order of the root help's "Subcommands:" section.
std::vector<std::string> Subcommands() {
  std::vector<std::string> names;
  bool in = false;
  for (const std::string& l : Lines(cli_test::Run("--help").out)) {
    if (l == "Subcommands:") {
      in = true;
      continue;
    }
    if (in && l.empty()) break;
    if (in && l.size() > 2 && l[0] == ' ' && l[1] == ' ' && l[2] != ' ')
      names.push_back(l.substr(2, l.find(' ', 2) - 2));
  }
  return names;
}

// "  fgc ..." lines under "Example(s)" of a help text.
std::vector<std::string> ExampleLines(const std::string& help) {
  std::vector<std::string> ex;
  bool in = false;
  for (const std::string& l : Lines(help)) {
    if (l.rfind("Example", 0) == 0)
      in = true;
    else if (in && l.rfind("  fgc ", 0) == 0)
      ex.push_back(l.substr(2));
    else if (in && !l.empty())
      in = false;
  }
  return ex;
}

TEST(HelpExamples, EverySubcommandHasHelpWithAnExample) {
  const std::vector<std::string> subs = Subcommands();
  ASSERT_GE(subs.size(), 16u) << "root help lists too few subcommands";
  for (const std::string& s : subs) {
    const CliResult r = cli_test::Run(s + " --help");
    EXPECT_EQ(r.code, 0) << s;
    EXPECT_NE(r.out.find("Options:"), std::string::npos) << s;
    EXPECT_FALSE(ExampleLines(r.out).empty()) << s << " --help has no example";
  }
  const CliResult root = cli_test::Run("--help");
  EXPECT_NE(root.out.find("docs/tutorial.md"), std::string::npos);
  EXPECT_NE(root.out.find("Exit codes"), std::string::npos);
}

TEST(HelpExamples, EveryExampleRunsAsWritten) {
  const fs::path dir =
      fs::temp_directory_path() / ("fgc_help_examples_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::create_directory_symlink(fs::path(FGC_SOURCE_DIR) / "data", dir / "data");
  int ran = 0, skipped = 0;
  std::vector<std::string> todo;
  for (const std::string& s : Subcommands())
    for (const std::string& ex : ExampleLines(cli_test::Run(s + " --help").out)) {
      if (ex.find('<') != std::string::npos) {  // needs a file of the user's own
        ++skipped;
        continue;
      }
      todo.push_back(ex);
    }
  for (int pass = 0; pass < 2 && !todo.empty(); ++pass) {
    std::vector<std::string> failed;
    for (const std::string& ex : todo) {
      const CliResult r = cli_test::Run(ex.substr(4) + " >/dev/null", 600, dir.string());
      if (r.code == 0) {
        ++ran;
      } else if (pass == 0) {
        failed.push_back(ex);
      } else {
        ADD_FAILURE() << ex << "\nexit " << r.code << "\n" << r.err;
      }
    }
    todo = failed;
  }
  EXPECT_GE(ran, 21);
  EXPECT_EQ(skipped, 0);
  // A few products the examples promise.
  for (const char* f : {"fgc_table.h", "tags.svg", "board.yaml", "clip.mp4", "tracks.csv",
                        "xypts.csv", "fitted.yaml", "report/report.json", "demo/summary.json",
                        "attitude/attitude.json", "simulate/fgc_simulate.csv", "camera.yaml"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  fs::remove_all(dir);
}

}  // namespace
