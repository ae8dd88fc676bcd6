// Tests of model/util: CSV parsing errors, atomic output, status values.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include "fgc/util/atomic_file.h"
#include "fgc/util/bounded_queue.h"
#include "fgc/util/csv.h"
#include "fgc/util/heap_tuning.h"
#include "fgc/util/input_file.h"
#include "fgc/util/sha256.h"
#include "fgc/util/status.h"

#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)  // ASan has its own allocator
#include <malloc.h>
#define FGC_TEST_GLIBC_MALLOC 1
#endif

namespace fs = std::filesystem;
using namespace fgc::util;

TEST(Csv, ParsesBomTrailingEmptyAndSpaces) {
  auto t = ParseCsv(
      "\xEF\xBB\xBF"
      "a,b,c\n 1, 2 ,3,,,\n4,5,6\n",
      "x.csv");
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t->header.size(), 3u);
  EXPECT_EQ(t->header[0], "a");
  ASSERT_EQ(t->rows.size(), 2u);
  EXPECT_EQ(t->rows[0].size(), 3u);
  EXPECT_DOUBLE_EQ(*t->Number(0, *t->Require("b")), 2.0);
  EXPECT_EQ(t->line_numbers[1], 3);
}

TEST(Csv, ErrorsNameFileLineAndColumn) {
  auto t = ParseCsv("x,y\n1,2\n3,abc\n", "pts.csv");
  ASSERT_TRUE(t.ok());
  const Expected<double> bad = t->Number(1, 1);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), StatusCode::kInvalidArgument);
  const std::string m = bad.status().message();
  EXPECT_NE(m.find("pts.csv:3"), std::string::npos) << m;
  EXPECT_NE(m.find("'y'"), std::string::npos) << m;
  EXPECT_NE(m.find("abc"), std::string::npos) << m;
  EXPECT_EQ(t->Require("z").status().message(), "pts.csv: missing column 'z' (found: x, y)");
  EXPECT_TRUE(std::isnan(*ParseCsv("x\nNaN\n", "n.csv")->Number(0, 0, true)));
}

TEST(Csv, RequireColumnsGivesIndicesInTheOrderAskedOrNamesTheFirstMissing) {
  auto t = ParseCsv("leg,z_m,x_m,y_m\nLF,3,1,2\n", "feet.csv");
  ASSERT_TRUE(t.ok());
  const Expected<std::vector<int>> cols = t->RequireColumns({"leg", "x_m", "y_m", "z_m"});
  ASSERT_TRUE(cols.ok()) << cols.status().message();
  EXPECT_EQ(*cols, (std::vector<int>{0, 2, 3, 1}));
  EXPECT_TRUE(t->RequireColumns({})->empty());
  const Expected<std::vector<int>> bad = t->RequireColumns({"leg", "q1_rad", "w_m"});
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(bad.status().message(), t->Require("q1_rad").status().message());
  EXPECT_EQ(bad.status().message(),
            "feet.csv: missing column 'q1_rad' (found: leg, z_m, x_m, y_m)");
}

TEST(Csv, EmptyAndMissingFiles) {
  EXPECT_FALSE(ParseCsv("", "e.csv").ok());
  auto m = ReadCsv("/nonexistent/file.csv");
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.status().code(), StatusCode::kNotFound);
  EXPECT_NE(m.status().message().find("/nonexistent/file.csv"), std::string::npos);
}

TEST(Csv, DoubleLists) {
  EXPECT_EQ((*ParseDoubleList("1,2.5,-3", "--t", 3))[1], 2.5);
  EXPECT_EQ(ParseDoubleList("1,2", "--t", 3).status().message(),
            "--t: expected 3 numbers, got 2 in '1,2'");
  EXPECT_EQ(ParseDoubleList("1,x,3", "--t", 3).status().message(),
            "--t: expected a comma-separated list of numbers, got '1,x,3'");
  EXPECT_EQ(*SplitNames("LF, RF"), (std::vector<std::string>{"LF", "RF"}));
  EXPECT_EQ(SplitNames("LF,,RF").status().message(), "empty name in list 'LF,,RF'");
}

TEST(Csv, FieldsAreQuotedAsRfc4180) {
  EXPECT_EQ(CsvField("LF"), "LF");
  EXPECT_EQ(CsvField(""), "");
  EXPECT_EQ(CsvField("we,ird\"name.csv"), "\"we,ird\"\"name.csv\"");
  EXPECT_EQ(CsvField("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(CsvField(" padded"), "\" padded\"");
  EXPECT_EQ(CsvField("LF,RF", /*always_quote=*/true), "\"LF,RF\"");
  EXPECT_EQ(CsvField("LF", /*always_quote=*/true), "\"LF\"");
  // Our reader gives the field back.
  EXPECT_EQ(SplitCsvLine("1," + CsvField("a,\"b\"") + ",2"),
            (std::vector<std::string>{"1", "a,\"b\"", "2"}));
}

TEST(AtomicFile, NothingLeftWithoutCommit) {
  fs::path dir = fs::temp_directory_path() / "fgc_atomic_test";
  fs::create_directories(dir);
  std::string path = (dir / "out.csv").string();
  fs::remove(path);
  {
    AtomicFileWriter w(path);
    w.stream() << "partial";
    EXPECT_FALSE(fs::exists(path));
  }
  EXPECT_FALSE(fs::exists(path));
  for (auto& e : fs::directory_iterator(dir)) ADD_FAILURE() << "left behind: " << e.path();
  {
    AtomicFileWriter w(path);
    w.stream() << "done";
    ASSERT_TRUE(w.Commit().ok());
  }
  std::ifstream f(path);
  std::string s;
  f >> s;
  EXPECT_EQ(s, "done");
  // Failures are statuses naming the output, and leave nothing behind.
  const std::string missing = (dir / "no/such/out.csv").string();
  AtomicFileWriter bad(missing);
  EXPECT_FALSE(bad.status().ok());
  bad.stream() << "lost";
  const Status commit = bad.Commit();
  EXPECT_EQ(commit.code(), StatusCode::kIoError);
  EXPECT_EQ(commit.message(), "cannot open output file for writing: " + missing);
  EXPECT_EQ(WriteFileAtomic("", "x").message(), "cannot write an output file with an empty name");
  EXPECT_EQ(EnsureDirectory(path + "/sub").code(), StatusCode::kIoError);  // under a file
  EXPECT_TRUE(EnsureDirectory((dir / "a/b").string()).ok());
  fs::remove_all(dir);
}

TEST(Expected, ValueAndError) {
  Expected<int> a = 3;
  EXPECT_TRUE(a.ok());
  EXPECT_EQ(*a, 3);
  Expected<int> b = NotFound("nope");
  EXPECT_FALSE(b.ok());
  EXPECT_THROW(b.value(), std::logic_error);
}

// ---- FGC_RETURN_IF_ERROR / FGC_ASSIGN_OR_RETURN -----------------------------------------

namespace {

int g_evaluations = 0;  // how often the argument expression ran

Status Step(bool ok) {
  ++g_evaluations;
  return ok ? Status::Ok() : InvalidArgument("step failed");
}

Expected<int> Half(int n) {
  ++g_evaluations;
  if (n % 2) return InvalidArgument("odd: " + std::to_string(n));
  return n / 2;
}

// Returns after the first failing step; `reached` counts the steps that ran to completion.
Status TwoSteps(bool first, bool second, int* reached) {
  FGC_RETURN_IF_ERROR(Step(first));
  ++*reached;
  FGC_RETURN_IF_ERROR(Half(second ? 2 : 3));  // an Expected works too
  ++*reached;
  return Status::Ok();
}

// Assigns into a declaration and into an existing variable; the error keeps code and message.
Expected<int> Quarter(int n) {
  FGC_ASSIGN_OR_RETURN(const int half, Half(n));
  int quarter = 0;
  FGC_ASSIGN_OR_RETURN(quarter, Half(half));
  return quarter;
}

Expected<std::string> MovesTheValue(Expected<std::string> in) {
  FGC_ASSIGN_OR_RETURN(std::string s, std::move(in));
  return s + "!";
}

}  // namespace

TEST(StatusMacros, ReturnIfErrorPropagatesTheFirstFailure) {
  int reached = 0;
  EXPECT_TRUE(TwoSteps(true, true, &reached).ok());
  EXPECT_EQ(reached, 2);
  reached = 0;
  g_evaluations = 0;
  const Status s = TwoSteps(false, true, &reached);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(s.message(), "step failed");
  EXPECT_EQ(reached, 0);
  EXPECT_EQ(g_evaluations, 1);  // evaluated once, nothing after it ran
  reached = 0;
  EXPECT_EQ(TwoSteps(true, false, &reached).message(), "odd: 3");
  EXPECT_EQ(reached, 1);
}

TEST(StatusMacros, AssignOrReturnUnwrapsOrPropagates) {
  g_evaluations = 0;
  Expected<int> q = Quarter(12);
  ASSERT_TRUE(q.ok());
  EXPECT_EQ(*q, 3);
  EXPECT_EQ(g_evaluations, 2);
  EXPECT_EQ(Quarter(6).status().message(), "odd: 3");  // the second step fails
  const Expected<int> first = Quarter(5);
  EXPECT_EQ(first.status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(first.status().message(), "odd: 5");
  EXPECT_EQ(*MovesTheValue(std::string("moved")), "moved!");
  EXPECT_EQ(MovesTheValue(NotFound("none")).status().code(), StatusCode::kNotFound);
}

TEST(StatusMacros, CliHelpersThrowTheMessage) {
  EXPECT_EQ(ValueOrThrow(Expected<int>(4)), 4);
  try {
    ThrowIfError(IoError("disk full"));
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "disk full");
  }
  EXPECT_NO_THROW(ThrowIfError(Status::Ok()));
  EXPECT_THROW(ValueOrThrow(Expected<int>(NotFound("x"))), Error);
}

// ---- streaming CSV reader and up-front input checks (issue 12 item 11) ----------------------

namespace {

// A fresh scratch folder, removed at scope exit.
struct TempDir {
  explicit TempDir(const std::string& name)
      : path(fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::string File(const std::string& name, const std::string& text) const {
    const std::string p = (path / name).string();
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  fs::path path;
};

// Sets an environment variable for the scope of the object.
struct ScopedEnv {
  ScopedEnv(const char* name, const char* value) : name_(name) { ::setenv(name, value, 1); }
  ~ScopedEnv() { ::unsetenv(name_); }
  const char* name_;
};

bool Contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

}  // namespace

TEST(CsvReader, StreamsRowsAndStopsAtTheFirstBadCell) {
  TempDir d("fgc_csvreader_cells");
  const std::string p = d.File("t.csv", "x,y\n1,2\n\n3,abc\n" + std::string("\0\0\0", 3));
  auto r = CsvReader::Open(p);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->header(), (std::vector<std::string>{"x", "y"}));
  const int cy = *r->Require("y");
  CsvRow row;
  ASSERT_TRUE(r->Next(&row));
  EXPECT_EQ(row.line(), 2);
  EXPECT_DOUBLE_EQ(*row.Number(cy), 2.0);
  ASSERT_TRUE(r->Next(&row));  // the empty line 3 is skipped
  EXPECT_EQ(row.line(), 4);
  EXPECT_EQ(row.Number(cy).status().message(), p + ":4: column 'y': expected a number, got 'abc'");
  // The NUL bytes after it are only seen when that line is read.
  EXPECT_FALSE(r->Next(&row));
  EXPECT_EQ(r->status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(r->status().message(), p + ":5: binary data (NUL byte); expected a text CSV file");
  EXPECT_EQ(r->Require("z").status().code(), StatusCode::kInvalidArgument);
}

TEST(CsvReader, RequireColumnsLikeTheTable) {
  auto r = CsvReader::FromString("b,a\n1,2\n", "r.csv");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(*r->RequireColumns({"a", "b"}), (std::vector<int>{1, 0}));
  EXPECT_EQ(r->RequireColumns({"a", "c", "d"}).status().message(),
            "r.csv: missing column 'c' (found: b, a)");
}

TEST(CsvReader, ShortRowsQuotedCellsAndUnterminatedLastLine) {
  auto r = CsvReader::FromString("a,b,c\n\"1,5\",\"say \"\"hi\"\"\", 3 \n4,5", "q.csv");
  ASSERT_TRUE(r.ok());
  CsvRow row;
  ASSERT_TRUE(r->Next(&row));
  ASSERT_EQ(row.size(), 3u);
  EXPECT_EQ(row[0], "1,5");
  EXPECT_EQ(row[1], "say \"hi\"");
  EXPECT_DOUBLE_EQ(*row.Number(2), 3.0);
  EXPECT_FALSE(row.unterminated());
  ASSERT_TRUE(r->Next(&row));
  EXPECT_TRUE(row.unterminated());
  EXPECT_EQ(row.fields_on_line(), 2u);
  const std::string short_row = row.Number(2).status().message();
  EXPECT_TRUE(Contains(short_row, "q.csv:3: column 'c' missing: the row has only 2 fields"))
      << short_row;
  EXPECT_FALSE(r->Next(&row));
  EXPECT_TRUE(r->status().ok());
  // A long bad cell is cut in the message.
  auto longcell = CsvReader::FromString("x\n" + std::string(500, 'z') + "\n", "l.csv");
  ASSERT_TRUE(longcell->Next(&row));
  const std::string cut = row.Number(0).status().message();
  EXPECT_LT(cut.size(), 150u) << cut;
  EXPECT_TRUE(Contains(cut, "zzz...'")) << cut;
}

TEST(CsvReader, LineEndsLfCrlfAndCrAloneAlsoAcrossTheBuffer) {
  // Rows of 10 bytes + CRLF; the 256 KiB read buffer ends between some CR and its LF.
  std::string text = "a,b\r\n";
  const int rows = 60000;  // 720 kB: several buffer refills
  for (int i = 0; i < rows; ++i) {
    char line[32];
    std::snprintf(line, sizeof line, "%04d,%05d\r\n", i % 10000, i % 100000);
    text += line;
  }
  TempDir d("fgc_csvreader_crlf");
  for (int shift = 0; shift < 3; ++shift) {  // move the CRLFs against the buffer end
    const std::string p = d.File("c.csv", std::string(static_cast<std::size_t>(shift), ' ') + text);
    auto r = CsvReader::Open(p);
    ASSERT_TRUE(r.ok()) << r.status().message();
    CsvRow row;
    int n = 0;
    while (r->Next(&row)) {
      ASSERT_EQ(row.size(), 2u) << "line " << row.line();
      ASSERT_EQ(row.line(), n + 2);  // no empty line from a split CRLF
      ++n;
    }
    EXPECT_TRUE(r->status().ok()) << r->status().message();
    EXPECT_EQ(n, rows);
  }
  auto cr = CsvReader::FromString("a,b\r1,2\r3,4\r", "cr.csv");
  CsvRow row;
  ASSERT_TRUE(cr->Next(&row));
  EXPECT_EQ(row.line(), 2);
  ASSERT_TRUE(cr->Next(&row));
  EXPECT_EQ(row.cell(1), "4");
  EXPECT_FALSE(cr->Next(&row));
}

TEST(CsvReader, LineLengthLimitNamesTheLine) {
  TempDir d("fgc_csvreader_long");
  // 2 MiB without a line end (what /dev/zero-like or binary data looks like, minus the NULs).
  const std::string p = d.File("long.csv", "x\n1\n" + std::string(2 << 20, '7'));
  auto r = CsvReader::Open(p);
  ASSERT_TRUE(r.ok());
  CsvRow row;
  ASSERT_TRUE(r->Next(&row));
  EXPECT_FALSE(r->Next(&row));
  EXPECT_EQ(r->status().message(),
            p + ":3: line longer than 1 MiB (1048576 bytes) without a line end; expected a text "
                "CSV file with lines up to 1 MiB");
  // A smaller limit from the options; the header line counts too.
  CsvReadOptions o;
  o.max_line_bytes = 8;
  auto h = CsvReader::FromString("abcdefghij\n1\n", "h.csv", o);
  ASSERT_FALSE(h.ok());
  EXPECT_TRUE(Contains(h.status().message(), "h.csv:1: line longer than 8 bytes"))
      << h.status().message();
}

TEST(CsvReader, NulAndUtf8AreCheckedPerLine) {
  auto nul = ParseCsv(std::string("a\n1\n2\0\n", 7), "n.csv");
  ASSERT_FALSE(nul.ok());
  EXPECT_EQ(nul.status().message(), "n.csv:3: binary data (NUL byte); expected a text CSV file");
  auto bad = ParseCsv("a\n1\n\xC3\x28\n", "u.csv");
  ASSERT_FALSE(bad.ok());
  EXPECT_TRUE(
      Contains(bad.status().message(), "u.csv:3: invalid byte 0xC3; the file is not valid UTF-8"))
      << bad.status().message();
  auto u16 = ParseCsv(std::string("\xFF\xFE"
                                  "a\0\n\0",
                                  6),
                      "w.csv");
  ASSERT_FALSE(u16.ok());
  EXPECT_TRUE(Contains(u16.status().message(), "w.csv: UTF-16 text (byte-order mark FF FE)"));
  EXPECT_EQ(detail::FindInvalidUtf8("ok\nok\n\xFF"), "3: invalid byte 0xFF");
}

TEST(CsvReader, EstimatesTheRowsLeftToReserveOnce) {
  std::string text = "x\n";
  for (int i = 0; i < 100000; ++i) text += "1234.5678\n";  // 10 bytes a row
  TempDir d("fgc_csvreader_estimate");
  auto r = CsvReader::Open(d.File("e.csv", text));
  ASSERT_TRUE(r.ok());
  CsvRow row;
  std::vector<double> v;
  std::size_t reallocations = 0;
  while (r->Next(&row)) {
    const std::size_t cap = v.capacity();
    ReserveForRows(v, *r);
    reallocations += v.capacity() != cap;
    v.push_back(*row.Number(0));
    if (v.size() == 1000) {
      EXPECT_NEAR(static_cast<double>(r->EstimatedRowsLeft()), 99000.0, 1000.0);
    }
  }
  EXPECT_EQ(v.size(), 100000u);
  EXPECT_LE(v.capacity(), 103000u);  // not doubled to 131072
  EXPECT_LE(reallocations, 3u);
}

TEST(InputFile, NonRegularFilesAreRejectedNamingThem) {
  auto zero = CsvReader::Open("/dev/zero");
  ASSERT_FALSE(zero.ok());
  EXPECT_EQ(zero.status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(zero.status().message(),
            "/dev/zero: not a regular file (a character device); expected a CSV file");
  auto urandom = ReadCsv("/dev/urandom");
  ASSERT_FALSE(urandom.ok());
  EXPECT_TRUE(Contains(urandom.status().message(), "/dev/urandom: not a regular file"));
  TempDir d("fgc_inputfile");
  auto dir = ReadYamlFile(d.path.string(), "a robot file (YAML)");
  ASSERT_FALSE(dir.ok());
  EXPECT_EQ(dir.status().message(),
            d.path.string() + ": not a regular file (a directory); expected a robot file (YAML)");
  // A FIFO is rejected without opening it for reading (that would block until a writer came).
  const std::string fifo = (d.path / "pipe.csv").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  auto pipe = CsvReader::Open(fifo);
  ASSERT_FALSE(pipe.ok());
  EXPECT_TRUE(
      Contains(pipe.status().message(), "pipe.csv: not a regular file (a FIFO (named pipe))"))
      << pipe.status().message();
  EXPECT_FALSE(CheckInputFile(fifo, 100, "x").ok());
  auto missing = CheckInputFile((d.path / "none.yaml").string(), 100, "a robot file (YAML)");
  EXPECT_EQ(missing.code(), StatusCode::kNotFound);
  EXPECT_TRUE(Contains(missing.message(),
                       "none.yaml: cannot open file (no such file); expected a robot file"))
      << missing.message();
  EXPECT_EQ(
      ReadYamlFile((d.path / "none.yaml").string(), "a robot file", "gone").status().message(),
      "gone");
}

TEST(InputFile, SizeLimitsAndTheirOverride) {
  TempDir d("fgc_inputfile_size");
  const std::string p = d.File("t.csv", "x\n" + std::string(100, '1') + "\n");  // 103 bytes
  CsvReadOptions o;
  o.max_file_bytes = 100;
  o.what = "a track CSV";
  auto r = CsvReader::Open(p, o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message(),
            p + ": 103 bytes is over the 100 bytes limit for a track CSV; expected a "
                "smaller file (FGC_MAX_INPUT_BYTES=<bytes> raises the limit)");
  EXPECT_TRUE(ReadCsv(p).ok());
  {
    ScopedEnv env("FGC_MAX_INPUT_BYTES", "50");
    EXPECT_EQ(*MaxInputBytes(kMaxYamlBytes), 50u);
    auto t = ReadCsv(p);
    ASSERT_FALSE(t.ok());
    EXPECT_TRUE(Contains(t.status().message(), "is over the 50 bytes limit"))
        << t.status().message();
    EXPECT_FALSE(ReadYamlFile(p, "a robot file").ok());
  }
  {
    ScopedEnv env("FGC_MAX_INPUT_BYTES", "12k");
    auto t = ReadCsv(p);
    ASSERT_FALSE(t.ok());
    EXPECT_EQ(t.status().message(),
              "FGC_MAX_INPUT_BYTES: expected a whole number of bytes > 0, got '12k'");
    EXPECT_EQ(MaxInputBytes(kMaxYamlBytes).status().code(), StatusCode::kInvalidArgument);
  }
  EXPECT_EQ(*MaxInputBytes(kMaxCsvStreamBytes), 2u << 30);
  EXPECT_EQ(DescribeBytes(kMaxCsvStreamBytes), "2 GiB");
  EXPECT_EQ(DescribeBytes(kMaxYamlBytes), "16 MiB");
  EXPECT_EQ(DescribeBytes(3 * kMiB / 2), "1.5 MiB");
}

// FIPS 180-4 / NIST examples, plus the padding edges (55, 56 and 64 bytes put the length in the
// first block, a second block and after a full block) against `sha256sum`.
TEST(Sha256, KnownDigests) {
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(Sha256Hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  for (const std::size_t n : {55u, 56u, 63u, 64u, 65u, 119u, 120u}) {
    const std::string s(n, 'x');
    int code = 0;
    const std::string path = ::testing::TempDir() + "/sha_" + std::to_string(n);
    std::ofstream(path, std::ios::binary) << s;
    FILE* p = ::popen(("sha256sum '" + path + "'").c_str(), "r");
    ASSERT_NE(p, nullptr);
    char buf[65] = {};
    const std::size_t got = std::fread(buf, 1, 64, p);
    code = ::pclose(p);
    std::remove(path.c_str());
    if (code != 0 || got != 64) GTEST_SKIP() << "no sha256sum";
    EXPECT_EQ(Sha256Hex(s), std::string(buf)) << n << " bytes";
  }
}

#if defined(FGC_TEST_GLIBC_MALLOC)
// RetainFreedHeapMemory must take effect (it once compiled to nothing: __GLIBC__ was tested before
// any C library header defined it). With it, a 20 MB block comes from the heap (glibc's default
// serves anything over 128 KB by mmap, which is what cost a page fault per page per detection).
TEST(HeapTuning, RetainFreedHeapMemoryServesLargeBlocksFromTheHeap) {
  fgc::util::RetainFreedHeapMemory();
  const struct mallinfo2 before = mallinfo2();
  void* block = std::malloc(20u << 20);
  ASSERT_NE(block, nullptr);
  const struct mallinfo2 during = mallinfo2();
  std::free(block);
  EXPECT_EQ(during.hblkhd, before.hblkhd) << "the block was mmapped";
  EXPECT_GE(during.arena, before.arena + (20u << 20) - (1u << 20)) << "the heap did not grow";
}
#endif

namespace fgc::util {
namespace {

// Items come out in the order they went in, across threads, with never more than `capacity`
// waiting; Close() ends a consumer after it has drained the queue.
TEST(BoundedQueue, FifoAcrossThreadsWithinCapacity) {
  BoundedQueue<int> q(3);
  std::atomic<int> pushed{0};
  std::thread producer([&] {
    for (int i = 0; i < 2000; ++i) {
      ASSERT_TRUE(q.WaitForRoom());
      ASSERT_TRUE(q.Push(i));
      ++pushed;
    }
    q.Close();
  });
  int expected = 0, item = -1, popped = 0;
  while (q.Pop(&item)) {
    EXPECT_EQ(item, expected++);
    ++popped;
    EXPECT_LE(pushed.load() - popped, 3);
  }
  producer.join();
  EXPECT_EQ(expected, 2000);
  EXPECT_FALSE(q.Pop(&item));  // stays ended
}

TEST(BoundedQueue, CloseWakesBlockedPushAndPop) {
  BoundedQueue<int> full(1);
  ASSERT_TRUE(full.Push(1));
  std::thread pusher([&] { EXPECT_FALSE(full.Push(2)); });  // blocks: full
  std::thread waiter([&] { EXPECT_FALSE(full.WaitForRoom()); });
  BoundedQueue<int> empty(1);
  std::thread popper([&] {
    int v = 0;
    EXPECT_FALSE(empty.Pop(&v));  // blocks: empty
  });
  std::this_thread::sleep_for(
      std::chrono::milliseconds(20));  // let them block (not a timing check)
  full.Close();
  empty.Close();
  pusher.join();
  waiter.join();
  popper.join();
  int v = 0;
  EXPECT_TRUE(full.Pop(&v));  // what was in before Close is still handed out
  EXPECT_EQ(v, 1);
  EXPECT_FALSE(full.Pop(&v));
  EXPECT_FALSE(full.Push(3));
}

}  // namespace
}  // namespace fgc::util
