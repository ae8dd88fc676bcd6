// util::OutputSet (all outputs of a command committed together) and the registry of
// temporaries that the CLI's interrupt handling removes (model/util/atomic_file.h).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../cli_runner.h"
#include "fgc/util/atomic_file.h"
#include "fgc/util/status.h"

namespace fgc::util {
namespace {

namespace fs = std::filesystem;
using cli_test::ReadFileText;
using cli_test::ScratchDir;

// Every entry under `dir` (hidden ones too), relative names, sorted, space-separated.
std::string Entries(const fs::path& dir) {
  std::vector<std::string> v;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    v.push_back(fs::relative(e.path(), dir).string());
  std::sort(v.begin(), v.end());
  std::string s;
  for (const std::string& x : v) s += x + " ";
  return s;
}

void Write(const std::string& p, const std::string& text) { std::ofstream(p) << text; }

// The staged temporary of a File()/Folder() that must succeed.
std::string Ok(Expected<std::string> staged) {
  EXPECT_TRUE(staged.ok()) << staged.status().message();
  return staged.ok() ? *staged : std::string();
}

// The message of a File()/Folder() that must fail.
std::string Fails(const Expected<std::string>& staged) {
  EXPECT_FALSE(staged.ok());
  EXPECT_EQ(staged.status().code(), StatusCode::kIoError);
  return staged.status().message();
}

TEST(OutputSet, CommitsEveryOutputTogether) {
  ScratchDir d("outset_commit");
  OutputSet outs;
  const std::string a = Ok(outs.File(d / "a.csv"));
  const std::string dir = Ok(outs.Folder(d / "rep"));
  // Temporaries beside the destinations, extension kept; nothing under the final names yet.
  EXPECT_EQ(fs::path(a).parent_path(), d.path());
  EXPECT_EQ(fs::path(a).extension(), ".csv");
  EXPECT_EQ(fs::path(a).filename().string().rfind(".a.tmp.", 0), 0u) << a;
  EXPECT_TRUE(fs::is_directory(dir));
  Write(a, "a\n");
  Write(dir + "/report.json", "{}\n");
  EXPECT_FALSE(fs::exists(d / "a.csv"));
  EXPECT_FALSE(fs::exists(d / "rep"));
  ASSERT_TRUE(outs.Commit().ok());
  EXPECT_EQ(Entries(d.path()), "a.csv rep rep/report.json ");
  EXPECT_EQ(ReadFileText(d / "a.csv"), "a\n");
}

TEST(OutputSet, WithoutCommitNothingIsLeft) {
  ScratchDir d("outset_abort");
  {
    OutputSet outs;
    Write(Ok(outs.File(d / "a.csv")), "a\n");
    Write(Ok(outs.Folder(d / "sub/rep")) + "/x.csv", "x\n");  // (creates the missing parent sub/)
    EXPECT_NE(Entries(d.path()), "sub ");
  }
  EXPECT_EQ(Entries(d.path()), "sub ");
}

TEST(OutputSet, ChecksDestinationsAtOnce) {
  ScratchDir d("outset_check");
  OutputSet outs;
  // A missing folder, an unwritable one (/proc refuses new files even for root), a folder
  // given as a file, the same file twice, a file given as a folder.
  Fails(outs.File(d / "no/such/a.csv"));
  EXPECT_EQ(Fails(outs.File("/proc/fgc_outset.csv"))
                .rfind("cannot open output file for writing: /proc/fgc_outset.csv", 0),
            0u);
  fs::create_directories(d / "dir");
  Fails(outs.File(d / "dir"));
  Ok(outs.File(d / "a.csv"));
  Fails(outs.File(d / "a.csv"));
  Write(d / "file", "f\n");
  EXPECT_EQ(Fails(outs.Folder(d / "file")),
            "cannot create directory: " + (d / "file") + ": Not a directory");
  EXPECT_EQ(ReadFileText(d / "file"), "f\n");
}

TEST(OutputSet, FolderMergeKeepsOtherFilesReplaceSwaps) {
  ScratchDir d("outset_folder");
  fs::create_directories(d / "merge");
  Write(d / "merge/keep.txt", "mine\n");
  Write(d / "merge/report.json", "old\n");
  fs::create_directories(d / "swap");
  Write(d / "swap/summary.json", "old\n");
  Write(d / "swap/stale.yaml", "old\n");
  OutputSet outs;
  const std::string m = Ok(outs.Folder(d / "merge/"));  // (a trailing slash is the same folder)
  const std::string s = Ok(outs.Folder(d / "swap", /*replace=*/true));
  Write(m + "/report.json", "new\n");
  fs::create_directories(s + "/logs");
  Write(s + "/logs/1.log", "new\n");
  Write(s + "/summary.json", "new\n");
  ASSERT_TRUE(outs.Commit().ok());
  EXPECT_EQ(Entries(d.path()),
            "merge merge/keep.txt merge/report.json swap swap/logs swap/logs/1.log "
            "swap/summary.json ");
  EXPECT_EQ(ReadFileText(d / "merge/report.json"), "new\n");
  EXPECT_EQ(ReadFileText(d / "merge/keep.txt"), "mine\n");
  EXPECT_EQ(ReadFileText(d / "swap/summary.json"), "new\n");
}

TEST(OutputSet, MessagesNameTheDestinations) {
  ScratchDir d("outset_names");
  OutputSet outs;
  const std::string a = Ok(outs.File(d / "a.csv"));
  const std::string dir = Ok(outs.Folder(d / "rep"));
  EXPECT_EQ(outs.Destinations("write failed: " + a + "; " + dir + "/x.csv"),
            "write failed: " + (d / "a.csv") + "; " + (d / "rep") + "/x.csv");
  const Status s = outs.WithDestinations(IoError("cannot open " + dir + "/cases.csv"));
  EXPECT_EQ(s.code(), StatusCode::kIoError);
  EXPECT_EQ(s.message(), "cannot open " + (d / "rep") + "/cases.csv");
  EXPECT_TRUE(outs.WithDestinations(Status::Ok()).ok());
}

TEST(OutputSet, DiscardDropsOneOutput) {
  ScratchDir d("outset_discard");
  OutputSet outs;
  Write(Ok(outs.File(d / "a.csv")), "a\n");
  Write(Ok(outs.File(d / "fig.png")), "png\n");
  outs.Discard(d / "fig.png");
  ASSERT_TRUE(outs.Commit().ok());
  EXPECT_EQ(Entries(d.path()), "a.csv ");
}

// What the interrupt handling does before it exits: every temporary of the process goes.
TEST(TempRegistry, RemoveRegisteredTempsRemovesStagedOutputsAndTempFiles) {
  ScratchDir d("outset_registry");
  OutputSet outs;
  Write(Ok(outs.File(d / "a.csv")), "a\n");
  Write(Ok(outs.Folder(d / "rep")) + "/x.csv", "x\n");
  const std::string video_tmp = TempPathFor(d / "clip.avi");  // (a tool writing it itself)
  Write(video_tmp, "frames\n");
  {
    AtomicFileWriter w(d / "b.csv");
    w.stream() << "b\n";
    RemoveRegisteredTemps();
  }
  EXPECT_EQ(Entries(d.path()), "");
  // A committed output is not a temporary any more.
  OutputSet done;
  Write(Ok(done.File(d / "c.csv")), "c\n");
  ASSERT_TRUE(done.Commit().ok());
  RemoveRegisteredTemps();
  EXPECT_EQ(Entries(d.path()), "c.csv ");
}

}  // namespace
}  // namespace fgc::util
