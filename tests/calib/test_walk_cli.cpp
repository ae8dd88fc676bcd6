// `fgc calibrate-walk` and `fgc validate` end to end through the CLI on the bundled
// real logs: report.json contract keys, the validate --json shape, the figure, and
// bad input (exit 2 with a message naming the flag, nothing written).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../cli_runner.h"
#include "fgc/model/robot_model.h"

namespace fgc {
namespace {

namespace fs = std::filesystem;
const std::string kImu = std::string(FGC_TEST_DATA_DIR) + "/samples/imu/";

class WalkCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("fgc_walk_cli_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string P(const std::string& f) const { return (dir_ / f).string(); }
  fs::path dir_;
};

TEST_F(WalkCli, CalibrateWalkReportContractAndValidateJsonShape) {
  const cli_test::CliResult fit =
      cli_test::Run("calibrate-walk --imu " + kImu +
                        "XYZ_no_1.csv --no-fgc --gait ambling --period 8.04 "
                        "--fit-mount-yaw --out " +
                        P("fitted.yaml") + " --report " + P("rep"),
                    120);
  ASSERT_EQ(fit.code, 0) << fit.all();
  EXPECT_EQ(cli_test::ForeignLogLine(fit.err), "") << fit.err;
  (void)util::ValueOrThrow(model::LoadRobot(P("fitted.yaml")));
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(P("rep/report.json")));
  ASSERT_TRUE(j["parameters"].is_array());
  bool stiffness = false, offset = false, shift = false;
  for (const auto& p : j["parameters"]) {
    for (const char* k :
         {"name", "value", "std", "std_log", "ci95_low", "ci95_high", "unit", "identifiable"})
      EXPECT_TRUE(p.contains(k)) << k << " in " << p.dump();
    const std::string name = p["name"];
    stiffness = stiffness || name == "link1.EI_x";
    offset = offset || name == "XYZ_no_1.csv.roll_offset";
    shift = shift || name == "XYZ_no_1.csv.phase_shift";
  }
  EXPECT_TRUE(stiffness && offset && shift);
  for (const char* k : {"chi2", "dof", "chi2_per_dof", "p_value", "ok", "worst_cases", "diagnosis"})
    EXPECT_TRUE(j["fit_quality"].contains(k)) << k;
  ASSERT_TRUE(j["phase_rms_deg"].contains("roll") && j["phase_rms_deg"].contains("pitch"));
  EXPECT_GT(j["phase_rms_deg"]["roll"].get<double>(), 0.0);
  ASSERT_TRUE(j["stiffness_combinations"].is_array());
  ASSERT_EQ(j["stiffness_combinations"].size(), 9u);
  for (const auto& c : j["stiffness_combinations"])
    for (const char* k : {"singular_value", "log_std", "identifiable", "fitted", "direction"})
      EXPECT_TRUE(c.contains(k)) << k;
  for (const char* f : {"parameters.csv", "phase_fit.csv", "combinations.csv", "phase_attitude.csv",
                        "measured_vs_predicted.png"})
    EXPECT_TRUE(fs::exists(P("rep/") + f)) << f;

  const cli_test::CliResult val =
      cli_test::Run("validate --robot " + P("fitted.yaml") + " --table-robot " +
                        std::string(FGC_TEST_DATA_DIR) + "/robots/ef1.yaml --imu " + kImu +
                        "XYZ_forwardNew_2.csv --fgc --period 8.04 "
                        "--walk-report " +
                        P("rep/report.json") + " --json --out " + P("val"),
                    120);
  ASSERT_EQ(val.code, 0) << val.all();
  const nlohmann::json v = nlohmann::json::parse(val.out);
  ASSERT_TRUE(v["files"].contains("XYZ_forwardNew_2.csv")) << val.out;
  const nlohmann::json& f = v["files"]["XYZ_forwardNew_2.csv"];
  for (const char* group : {"phase_rms_deg", "p2p_error_deg"})
    for (const char* axis : {"roll", "pitch"}) {
      ASSERT_TRUE(f[group][axis].is_number()) << group << "." << axis << " in " << f.dump();
      if (std::string(group) == "phase_rms_deg") {
        EXPECT_GT(f[group][axis].get<double>(), 0.0);
      }
    }
  EXPECT_EQ(v["mount_yaw_source"], P("rep/report.json"));
  EXPECT_TRUE(fs::exists(P("val/validate.json")));
  EXPECT_TRUE(fs::exists(P("val/validate.png")));
}

TEST_F(WalkCli, BadInputIsAUsageErrorNamingTheFlag) {
  struct Row {
    std::string args, expect;
  };
  const std::string log = kImu + "XYZ_no_1.csv";
  const std::vector<Row> rows = {
      {"calibrate-walk --imu " + P("missing.csv") + " --out " + P("o.yaml"), "--imu: no such file"},
      {"calibrate-walk --imu " + log + " --period 0 --out " + P("o.yaml"), "--period"},
      {"calibrate-walk --imu " + log + " --period -8 --out " + P("o.yaml"), "--period"},
      {"calibrate-walk --imu " + log + " --gait gallop --out " + P("o.yaml"), "--gait"},
      {"calibrate-walk --imu " + log + " --fgc --no-fgc --out " + P("o.yaml"), "--fgc/--no-fgc"},
      {"calibrate-walk --imu " + log + " --bins 2 --out " + P("o.yaml"), "--bins"},
      {"calibrate-walk --imu " + log + " --loss foo --out " + P("o.yaml"), "--loss"},
      {"validate --robot " + std::string(FGC_TEST_DATA_DIR) + "/robots/ef1.yaml --imu " +
           P("missing.csv"),
       "--imu: no such file"},
      {"validate --robot " + std::string(FGC_TEST_DATA_DIR) + "/robots/ef1.yaml --imu " + log +
           " --period 0",
       "--period"},
      {"validate --robot " + std::string(FGC_TEST_DATA_DIR) + "/robots/ef1.yaml --imu " + log +
           " --gait gallop",
       "--gait"},
      {"validate --imu " + log, "--robot"},
      {"validate --robot " + std::string(FGC_TEST_DATA_DIR) + "/robots/ef1.yaml --imu " + log +
           " --nuisance some",
       "--nuisance"},
  };
  for (const Row& r : rows) {
    const cli_test::CliResult run = cli_test::Run(
        r.args + (r.args.rfind("calibrate-walk", 0) == 0 ? " --report " + P("rep") : ""), 60);
    EXPECT_EQ(run.code, 2) << r.args << "\n" << run.all();
    EXPECT_NE(run.err.find(r.expect), std::string::npos) << r.args << "\n" << run.err;
    EXPECT_FALSE(fs::exists(P("o.yaml"))) << r.args;
    EXPECT_FALSE(fs::exists(P("rep/report.json"))) << r.args;
  }
}

TEST_F(WalkCli, UnreadableLogIsARuntimeErrorNamingTheFile) {
  std::ofstream(P("other.csv")) << "a,b,c\n1,2,3\n";
  const cli_test::CliResult c = cli_test::Run(
      "calibrate-walk --imu " + P("other.csv") + " --out " + P("o.yaml") + " --report " + P("rep"),
      60);
  EXPECT_EQ(c.code, 1) << c.all();
  EXPECT_NE(c.err.find("other.csv: unknown IMU log layout"), std::string::npos) << c.err;
  EXPECT_FALSE(fs::exists(P("o.yaml")));
  EXPECT_FALSE(fs::exists(P("rep/report.json")));
}

}  // namespace
}  // namespace fgc
