// Tests of model/util: CSV parsing errors, atomic output, status values.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "model/util/atomic_file.h"
#include "model/util/csv.h"
#include "model/util/status.h"

namespace fs = std::filesystem;
using namespace fgc::util;

TEST(Csv, ParsesBomTrailingEmptyAndSpaces) {
  auto t = ParseCsv("\xEF\xBB\xBF" "a,b,c\n 1, 2 ,3,,,\n4,5,6\n", "x.csv");
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t->header.size(), 3u);
  EXPECT_EQ(t->header[0], "a");
  ASSERT_EQ(t->rows.size(), 2u);
  EXPECT_EQ(t->rows[0].size(), 3u);
  EXPECT_DOUBLE_EQ(t->Number(0, t->Require("b")), 2.0);
  EXPECT_EQ(t->line_numbers[1], 3);
}

TEST(Csv, ErrorsNameFileLineAndColumn) {
  auto t = ParseCsv("x,y\n1,2\n3,abc\n", "pts.csv");
  ASSERT_TRUE(t.ok());
  try {
    t->Number(1, 1);
    FAIL();
  } catch (const Error& e) {
    std::string m = e.what();
    EXPECT_NE(m.find("pts.csv:3"), std::string::npos) << m;
    EXPECT_NE(m.find("'y'"), std::string::npos) << m;
    EXPECT_NE(m.find("abc"), std::string::npos) << m;
  }
  EXPECT_THROW(t->Require("z"), Error);
  EXPECT_TRUE(std::isnan(ParseCsv("x\nNaN\n", "n.csv")->Number(0, 0, true)));
}

TEST(Csv, EmptyAndMissingFiles) {
  EXPECT_FALSE(ParseCsv("", "e.csv").ok());
  auto m = ReadCsv("/nonexistent/file.csv");
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.status().code(), StatusCode::kNotFound);
  EXPECT_NE(m.status().message().find("/nonexistent/file.csv"), std::string::npos);
}

TEST(Csv, DoubleLists) {
  EXPECT_EQ(ParseDoubleList("1,2.5,-3", "--t", 3)[1], 2.5);
  EXPECT_THROW(ParseDoubleList("1,2", "--t", 3), Error);
  EXPECT_THROW(ParseDoubleList("1,x,3", "--t", 3), Error);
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
    w.Commit();
  }
  std::ifstream f(path);
  std::string s;
  f >> s;
  EXPECT_EQ(s, "done");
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
