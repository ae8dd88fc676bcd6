// Runs the built `fgc analyse ...` on the sample logs and checks the output contract
// (JSON keys of issue 6), exit codes and error messages.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../cli_runner.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct CliRun {
  int code;
  std::string output;  // stdout + stderr
};

// $FGC_CLI_OVERRIDE lets a developer point the test at another build of fgc (see cli_runner.h).
CliRun Exec(const std::string& args) {
  const fgc::cli_test::CliResult c = fgc::cli_test::Run(args);
  return {c.code, c.all()};
}

std::string Sample(const std::string& rel) {
  return "'" + std::string(FGC_TEST_DATA_DIR) + "/samples/" + rel + "'";
}

fs::path TempDir(const std::string& name) {
  fs::path d =
      fs::temp_directory_path() / ("fgc_analysis_cli_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

json Load(const fs::path& p) {
  std::ifstream f(p);
  return json::parse(f);
}

const json& Reference() {
  static const json ref = [] {
    std::ifstream f(std::string(FGC_SOURCE_DIR) + "/tests/analysis/reference/reference.json");
    return json::parse(f);
  }();
  return ref;
}

// Every number, string and array of `ref` (tests/analysis/reference/reference.json,
// the independent numpy implementation; README.md there) is in `got` with the same
// value (numbers within 1e-6 absolute or relative: the CLI writes them rounded),
// so swapped groups, inverted ratios or a wrong unit fail. Keys in `skip` are not
// part of the CLI's JSON.
void ExpectMatchesReference(const json& got, const json& ref, const std::string& where,
                            const std::vector<std::string>& skip = {}) {
  if (ref.is_object()) {
    ASSERT_TRUE(got.is_object()) << where;
    for (auto it = ref.begin(); it != ref.end(); ++it) {
      if (std::find(skip.begin(), skip.end(), it.key()) != skip.end()) continue;
      ASSERT_TRUE(got.contains(it.key())) << where << "." << it.key();
      ExpectMatchesReference(got[it.key()], it.value(), where + "." + it.key(), skip);
    }
  } else if (ref.is_array()) {
    ASSERT_TRUE(got.is_array()) << where;
    ASSERT_EQ(got.size(), ref.size()) << where;
    for (std::size_t i = 0; i < ref.size(); ++i)
      ExpectMatchesReference(got[i], ref[i], where + "[" + std::to_string(i) + "]", skip);
  } else if (ref.is_number()) {
    ASSERT_TRUE(got.is_number()) << where;
    const double g = got.get<double>(), r = ref.get<double>();
    EXPECT_LE(std::abs(g - r), 1e-6 * std::max(1.0, std::abs(r)))
        << where << ": " << g << " vs " << r;
  } else {
    EXPECT_EQ(got, ref) << where;
  }
}

void ExpectAxes(const json& j, const std::string& where) {
  for (const char* ax : {"roll", "pitch", "yaw"})
    for (const char* k : {"mean_max_deg", "mean_min_deg", "mean_p2p_deg"})
      EXPECT_TRUE(j.contains(ax) && j[ax].contains(k) && j[ax][k].is_number())
          << where << "." << ax << "." << k;
}

TEST(AnalysisCli, AttitudeJsonContract) {
  const fs::path out = TempDir("att");
  const CliRun r =
      Exec("analyse attitude --fgc " + Sample("imu/XYZ_forwardNew_2.csv") + " --no-fgc " +
           Sample("imu/XYZ_no_1.csv") + " --out '" + out.string() + "' --no-plot");
  ASSERT_EQ(r.code, 0) << r.output;
  const json j = Load(out / "attitude.json");
  for (const char* name : {"XYZ_forwardNew_2.csv", "XYZ_no_1.csv"}) {
    ASSERT_TRUE(j["files"].contains(name)) << j["files"].dump();
    const json& f = j["files"][name];
    for (const char* k : {"group", "onset_s", "end_s", "end_reason", "period_s", "cycles"})
      EXPECT_TRUE(f.contains(k)) << name << " " << k;
    ASSERT_TRUE(f["rest_deg"].is_array());
    EXPECT_EQ(f["rest_deg"].size(), 3u);
    ExpectAxes(f, name);
  }
  EXPECT_EQ(j["files"]["XYZ_no_1.csv"]["group"], "no_fgc");
  EXPECT_EQ(j["files"]["XYZ_no_1.csv"]["end_reason"], "attitude_limit");
  EXPECT_EQ(j["files"]["XYZ_forwardNew_2.csv"]["end_reason"], "gyro_quiet");
  for (const char* g : {"fgc", "no_fgc"}) {
    ExpectAxes(j["groups"][g], g);
    EXPECT_TRUE(j["groups"][g]["cycles"].is_number_integer());
  }
  for (const char* k : {"roll_p2p", "pitch_p2p", "yaw_p2p", "roll_max", "pitch_max"})
    EXPECT_TRUE(j["ratios"][k].is_number()) << k;
  ExpectMatchesReference(j["files"], Reference()["attitude"]["files"], "attitude.files",
                         {"cycle_max_deg", "cycle_min_deg"});
  ExpectMatchesReference(j["groups"], Reference()["attitude"]["groups"], "attitude.groups");
  ExpectMatchesReference(j["ratios"], Reference()["attitude"]["ratios"], "attitude.ratios");
  EXPECT_TRUE(fs::exists(out / "attitude_series.csv"));
  EXPECT_TRUE(fs::exists(out / "attitude_cycles.csv"));
  fs::remove_all(out);
}

TEST(AnalysisCli, TrackJsonContractAndFpsRequired) {
  const fs::path out = TempDir("trk");
  const std::string files = "--fgc " + Sample("dltdv/data_10xypts.csv") + " --no-fgc " +
                            Sample("dltdv/data_03_1xypts.csv");
  const CliRun no_fps = Exec("analyse track " + files + " --out '" + out.string() + "' --no-plot");
  EXPECT_EQ(no_fps.code, 2) << no_fps.output;
  EXPECT_NE(no_fps.output.find("--fps"), std::string::npos) << no_fps.output;
  EXPECT_FALSE(fs::exists(out / "track.json"));
  const CliRun r =
      Exec("analyse track " + files + " --fps 60 --out '" + out.string() + "' --no-plot");
  ASSERT_EQ(r.code, 0) << r.output;
  const json j = Load(out / "track.json");
  for (const char* name : {"data_10xypts.csv", "data_03_1xypts.csv"}) {
    ASSERT_TRUE(j["files"].contains(name));
    for (const char* k :
         {"speed_mm_s", "vertical_spread_mm", "vertical_p2p_mm", "cycles", "valid_frames"})
      EXPECT_TRUE(j["files"][name][k].is_number()) << name << " " << k;
  }
  for (const char* g : {"fgc", "no_fgc"})
    for (const char* k : {"speed_mm_s", "vertical_spread_mm", "vertical_p2p_mm"})
      EXPECT_TRUE(j["groups"][g][k].is_number()) << g << " " << k;
  ExpectMatchesReference(j["files"], Reference()["track"]["files"], "track.files");
  ExpectMatchesReference(j["groups"], Reference()["track"]["groups"], "track.groups");
  EXPECT_TRUE(fs::exists(out / "track_bands.csv"));
  const CliRun bad_scale = Exec("analyse track " + files + " --fps 60 --mm-per-px 490/0 --out '" +
                                out.string() + "' --no-plot");
  EXPECT_EQ(bad_scale.code, 2);
  EXPECT_NE(bad_scale.output.find("--mm-per-px"), std::string::npos);
  fs::remove_all(out);
}

TEST(AnalysisCli, TrialsFromTheSampleManifest) {
  const fs::path out = TempDir("tri");
  const CliRun r = Exec("analyse trials --manifest " + Sample("trials.yaml") + " --out '" +
                        out.string() + "' --no-plot");
  ASSERT_EQ(r.code, 0) << r.output;
  const json j = Load(out / "trials.json");
  EXPECT_EQ(j["conditions"]["fgc"]["text"], "10/10");
  EXPECT_EQ(j["conditions"]["no_fgc"]["text"], "3/10");
  EXPECT_TRUE(j["fisher_exact_p"].is_number());
  fs::remove_all(out);
}

TEST(AnalysisCli, UnknownLayoutFailsWithColumnsAndNoOutput) {
  const fs::path out = TempDir("bad");
  fs::create_directories(out);
  {
    std::ofstream f(out / "weird.csv");
    f << "alpha,beta\n1,2\n";
  }
  const CliRun r = Exec("analyse attitude --fgc '" + (out / "weird.csv").string() + "' --out '" +
                        (out / "res").string() + "' --no-plot");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("found: alpha, beta"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out / "res" / "attitude.json"));
  const CliRun none = Exec("analyse attitude --out '" + (out / "res").string() + "'");
  EXPECT_EQ(none.code, 2) << none.output;
  fs::remove_all(out);
}

}  // namespace
