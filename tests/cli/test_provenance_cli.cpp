// `fgc --version` and the provenance every JSON report and fitted robot file records: tool
// version, command line and the SHA-256 of each input (checked against coreutils' sha256sum).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <regex>

#include "fgc/model/robot_model.h"
#include "tests/cli_runner.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string Sha256sum(const std::string& path) {
  std::string out;
  if (FILE* p = ::popen(("sha256sum '" + path + "'").c_str(), "r")) {
    char buf[256];
    while (std::fgets(buf, sizeof buf, p)) out += buf;
    ::pclose(p);
  }
  return out.substr(0, 64);
}

fs::path Temp(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("fgc_prov_cli." + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d.parent_path());
  return d;
}

TEST(ProvenanceCli, VersionPrintsVersionAndRevision) {
  const fgc::cli_test::CliResult r = fgc::cli_test::Run("--version");
  ASSERT_EQ(r.code, 0) << r.all();
  EXPECT_TRUE(std::regex_search(
      r.out, std::regex(R"(^fgc \d+\.\d+\.\d+ \(git ([0-9a-f]{12}(-dirty)?|unknown)\))")))
      << r.out;
}

TEST(ProvenanceCli, AnalysisJsonNamesItsInputsWithTheirHashes) {
  const std::string a = std::string(FGC_TEST_DATA_DIR) + "/samples/imu/XYZ_forwardNew_2.csv";
  const std::string b = std::string(FGC_TEST_DATA_DIR) + "/samples/imu/XYZ_no_1.csv";
  const fs::path out = Temp("att");
  const fgc::cli_test::CliResult r =
      fgc::cli_test::Run("analyse attitude --fgc '" + a + "' --no-fgc '" + b + "' --out '" +
                         out.string() + "' --no-plot");
  ASSERT_EQ(r.code, 0) << r.all();
  const json p = json::parse(std::ifstream(out / "attitude.json"))["provenance"];
  EXPECT_EQ(p["tool"], "fgc");
  EXPECT_EQ(p["command_line"][1], "analyse");
  EXPECT_EQ(p["command_line"][2], "attitude");
  ASSERT_EQ(p["inputs"].size(), 2u) << p.dump();
  EXPECT_EQ(p["inputs"][0]["path"], a);
  EXPECT_EQ(p["inputs"][0]["sha256"], Sha256sum(a));
  EXPECT_EQ(p["inputs"][1]["sha256"], Sha256sum(b));
  EXPECT_EQ(p["inputs"][1]["size_bytes"], fs::file_size(b));
}

TEST(ProvenanceCli, CalibrationReportAndFittedRobotRecordTheRun) {
  const std::string data = FGC_TEST_DATA_DIR;
  const std::string experiment = data + "/experiments/ef1_lf_bench_virtual.yaml";
  const fs::path out = Temp("cal");
  fs::create_directories(out);
  const fgc::cli_test::CliResult r = fgc::cli_test::Run(
      "calibrate --robot '" + data + "/robots/ef1.yaml' --experiment '" + experiment + "' --out '" +
      (out / "fit.yaml").string() + "' --report '" + (out / "rep").string() + "'");
  ASSERT_EQ(r.code, 0) << r.all();
  const json p = json::parse(std::ifstream(out / "rep" / "report.json"))["provenance"];
  const YAML::Node y = YAML::LoadFile((out / "fit.yaml").string())["provenance"];
  ASSERT_TRUE(y.IsMap());
  EXPECT_EQ(y["tool_version"].as<std::string>(), p["tool_version"].get<std::string>());
  ASSERT_EQ(p["inputs"].size(), 2u) << p.dump();
  ASSERT_EQ(y["inputs"].size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const std::string path = p["inputs"][i]["path"];
    EXPECT_EQ(p["inputs"][i]["sha256"], Sha256sum(path)) << path;
    EXPECT_EQ(y["inputs"][i]["sha256"].as<std::string>(), Sha256sum(path)) << path;
  }
  EXPECT_EQ(p["inputs"][1]["path"], experiment);
  // The fitted file is a robot file again, provenance and all.
  auto fitted = fgc::model::LoadRobot((out / "fit.yaml").string());
  EXPECT_TRUE(fitted.ok()) << fitted.status().message();
  fs::remove_all(out.parent_path());
}

}  // namespace
