// CLI contract of the fgc commands: flags, JSON keys, CSV columns, exit codes,
// the c-header compiles as C, no output left behind on failure.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../cli_runner.h"
#include "sweep_reference.h"

namespace fs = std::filesystem;

namespace {
struct CliResult {
  int code;
  std::string out;
};
CliResult Cli(const std::string& args) {
  const fgc::cli_test::CliResult c = fgc::cli_test::Run(args);
  return {c.code, c.all()};
}
std::string ReadAll(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}
fs::path TempDir(const std::string& name) {
  fs::path d =
      fs::temp_directory_path() / ("fgc_cli_test_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
}  // namespace

TEST(CliFgc, DistributeJsonKeys) {
  CliResult r = Cli("distribute --stance RF,LH,RH --nominal --angle-deg 180 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("forces_N"));
  ASSERT_TRUE(j.contains("wrench_residual"));
  ASSERT_TRUE(j.contains("kkt_residual"));
  ASSERT_TRUE(j.contains("active_bounds"));
  EXPECT_EQ(j["forces_N"].size(), 3u);
  EXPECT_NEAR(j["forces_N"]["RF"][2].get<double>(), -2.3046, 1e-3);  // force_qp.py
  EXPECT_TRUE(j["active_bounds"].empty());
  EXPECT_LT(j["kkt_residual"].get<double>(), 1e-9);
}

TEST(CliFgc, DistributeFeetFileAndInfeasibleBounds) {
  fs::path d = TempDir("feet");
  std::ofstream(d / "feet.csv") << "leg,x_m,y_m,z_m\nRF,0.115,-0.09,-0.03\nLH,-0.115,0.09,-0.03\n"
                                   "RH,-0.115,-0.09,-0.03\n";
  CliResult r =
      Cli("distribute --stance RF,LH,RH --feet " + (d / "feet.csv").string() + " --bound 1 --json");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("\"status\": \"infeasible\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("cannot balance"), std::string::npos);
  std::ofstream(d / "bad.csv") << "leg,x_m,y_m,z_m\nRF,0.115,abc,-0.03\n";
  r = Cli("distribute --stance RF --feet " + (d / "bad.csv").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("bad.csv:2"), std::string::npos) << r.out;
  fs::remove_all(d);
}

TEST(CliFgc, BadFlagValuesExitTwo) {
  EXPECT_EQ(Cli("distribute --stance XX --nominal").code, 2);
  EXPECT_EQ(Cli("distribute --stance RF --nominal --s -1").code, 2);
  EXPECT_EQ(Cli("compensate --gait gallop --out /tmp/x.csv").code, 2);
  EXPECT_EQ(Cli("compensate --period 0 --out /tmp/x.csv").code, 2);
  CliResult r = Cli("compensate --format xml --out /tmp/x.csv");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--format"), std::string::npos);
}

TEST(CliFgc, CompensateFormatsAndNoFgc) {
  fs::path d = TempDir("comp");
  CliResult r =
      Cli("compensate --gait ambling --period 8 --no-fgc --out " + (d / "t.csv").string());
  ASSERT_EQ(r.code, 0) << r.out;
  std::istringstream csv(ReadAll(d / "t.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("sample,t_s,phase,leg,stance,dq1_rad,dq2_rad,dq3_rad,", 0), 0u);
  int rows = 0;
  while (std::getline(csv, line)) {
    ++rows;
    std::stringstream ss(line);
    std::string cell;
    for (int c = 0; c < 8; ++c) {
      std::getline(ss, cell, ',');
      if (c >= 5) {
        EXPECT_EQ(std::stod(cell), 0.0) << line;
      }
    }
  }
  EXPECT_EQ(rows, 32);
  r = Cli("compensate --gait ambling --period 8 --format c-header --out " + (d / "t.h").string());
  ASSERT_EQ(r.code, 0) << r.out;
  std::ofstream(d / "use.c")
      << "#include \"t.h\"\nfloat f(void){return fgc_dq_rad[FGC_NUM_SAMPLES-1]"
         "[FGC_NUM_LEGS-1][FGC_NUM_JOINTS-1] + fgc_t_s[0] + FGC_PERIOD_S;}\n"
         "int g(void){return fgc_stance[0][0] + (fgc_leg_names[0][0]=='L');}\n";
  const std::string cc = "cc -std=c99 -Wall -Werror -fsyntax-only -I" + d.string() + " " +
                         (d / "use.c").string() + " 2>&1";
  EXPECT_EQ(std::system(cc.c_str()), 0);
  r = Cli("compensate --gait trot --period 4 --format json --samples-per-phase 2 --out " +
          (d / "t.json").string());
  ASSERT_EQ(r.code, 0) << r.out;
  auto j = nlohmann::json::parse(ReadAll(d / "t.json"));
  EXPECT_EQ(j["samples"].size(), 4u);
  EXPECT_EQ(j["gait"], "trot");
  r = Cli("compensate --online --tick 0.5 --out " + (d / "o.csv").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(ReadAll(d / "o.csv").find("\n15,7.5,"), std::string::npos);
  fs::remove_all(d);
}

TEST(CliFgc, UnreadableRobotLeavesNoOutput) {
  fs::path d = TempDir("norobot");
  CliResult r = Cli("compensate --robot /nonexistent.yaml --out " + (d / "t.csv").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("nonexistent.yaml"), std::string::npos);
  EXPECT_FALSE(fs::exists(d / "t.csv"));
  fs::remove_all(d);
}

TEST(CliFgc, SimulateAndSweepWriteTheirFiles) {
  fs::path d = TempDir("sim");
  CliResult r = Cli("simulate --gait ambling --period 8 --tick 0.5 --out " + d.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("peak-to-peak roll"), std::string::npos);
  EXPECT_EQ(ReadAll(d / "fgc_simulate.csv")
                .rfind("t_s,phase,stance,roll_nofgc_deg,pitch_nofgc_deg,"
                       "com_dz_nofgc_mm,roll_fgc_deg,",
                       0),
            0u);
  auto j = nlohmann::json::parse(ReadAll(d / "fgc_simulate.json"));
  EXPECT_LT(j["fgc"]["pitch_p2p_deg"].get<double>(), j["no_fgc"]["pitch_p2p_deg"].get<double>());
  r = Cli("sweep --points 5 --s-values 10,500 --out " + d.string());
  ASSERT_EQ(r.code, 0) << r.out;
  std::string csv = ReadAll(d / "fgc_sweep.csv");
  EXPECT_EQ(csv.rfind("s,D_m_mm,leg,dz_mm,fz_N\n", 0), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 2 * 5 * 3);
  // The numbers: every row against the independent reference (sweep_reference.h,
  // tests/fgc/reference/sweep.py); the CSV has 12 significant digits.
  {
    std::istringstream in(csv);
    std::string line;
    std::getline(in, line);  // header
    for (const fgc::testing::SweepReferenceRow& ref : fgc::testing::kSweepReference) {
      ASSERT_TRUE(std::getline(in, line));
      std::istringstream ls(line);
      std::string f[5];
      for (std::string& v : f) std::getline(ls, v, ',');
      EXPECT_EQ(std::stod(f[0]), ref.s) << line;
      EXPECT_NEAR(std::stod(f[1]), ref.dm_mm, 1e-9) << line;
      EXPECT_EQ(f[2], ref.leg) << line;
      EXPECT_NEAR(std::stod(f[3]), ref.dz_mm, 1e-7) << line;
      EXPECT_NEAR(std::stod(f[4]), ref.fz_N, 1e-8) << line;
    }
  }
  EXPECT_EQ(Cli("sweep --dm-range-mm 5,-5 --out " + d.string()).code, 2);
  fs::remove_all(d);
}
