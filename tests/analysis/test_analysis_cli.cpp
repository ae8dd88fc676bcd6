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
#include <sstream>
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

// One track_series.csv column per frame (the file name is plain, so a comma split is enough).
std::vector<double> SeriesColumn(const fs::path& csv, const std::string& name) {
  std::ifstream f(csv);
  std::string line;
  std::getline(f, line);
  std::vector<std::string> head;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) head.push_back(c);
  const auto col = std::find(head.begin(), head.end(), name) - head.begin();
  std::vector<double> out;
  while (std::getline(f, line)) {
    std::stringstream ls(line);
    std::string c;
    for (long i = 0; i <= col; ++i) std::getline(ls, c, ',');
    out.push_back(std::stod(c));
  }
  return out;
}

// --dltdv-origin and --y-up/--y-down on a synthetic xypts track (30 fps, 12 s, a vertical wobble
// on a slope): origin 1 moves every position by one pixel, --y-up flips the vertical, and
// track.json records scale, origin, y axis, period and which of them were defaults (warned
// about on stderr).
TEST(AnalysisCli, TrackPixelConventionIsAFlagAndRecorded) {
  const fs::path dir = TempDir("conv");
  fs::create_directories(dir);
  {
    std::ofstream f(dir / "syn.csv");
    f << "pt1_cam1_X,pt1_cam1_Y\n";
    for (int k = 0; k < 360; ++k)
      f << 800 - 0.3 * k << "," << 400 + 0.05 * k + 6 * std::sin(2 * M_PI * k / 90.0) << "\n";
  }
  auto run = [&](const std::string& name, const std::string& flags, json* j) {
    const fs::path out = dir / name;
    const fgc::cli_test::CliResult r =
        fgc::cli_test::Run("analyse track --no-fgc '" + (dir / "syn.csv").string() +
                           "' --fps 30 --no-plot " + flags + " --out '" + out.string() + "'");
    EXPECT_EQ(r.code, 0) << r.all();
    *j = Load(out / "track.json");
    return r;
  };
  json def, down, shifted, up;
  const fgc::cli_test::CliResult r0 = run("def", "", &def);
  const json& m0 = def["method"];
  EXPECT_NEAR(m0["scale_mm_per_px"].get<double>(), 490.0 / 1733.0, 1e-12);
  EXPECT_EQ(m0["dltdv_origin"], 0);
  EXPECT_EQ(m0["y_axis"], "down");
  EXPECT_EQ(m0["period_s"], 8.04);
  EXPECT_EQ(m0["defaults_used"], json({"scale_mm_per_px", "dltdv_origin", "y_axis", "period_s"}));
  for (const char* flag : {"--mm-per-px not given", "--dltdv-origin not given",
                           "--y-up/--y-down not given", "--period not given"})
    EXPECT_NE(r0.err.find(std::string("warning: analyse track: ") + flag), std::string::npos)
        << r0.err;

  const std::string fixed = "--mm-per-px 0.5 --period 3 ";
  const fgc::cli_test::CliResult r1 = run("down", fixed + "--dltdv-origin 0 --y-down", &down);
  EXPECT_EQ(down["method"]["defaults_used"], json::array());
  EXPECT_EQ(r1.err.find("warning: analyse track"), std::string::npos) << r1.err;
  EXPECT_EQ(down["method"]["scale_mm_per_px"], 0.5);
  EXPECT_EQ(down["method"]["period_s"], 3.0);
  run("shifted", fixed + "--dltdv-origin 1 --y-down", &shifted);
  EXPECT_EQ(shifted["method"]["dltdv_origin"], 1);
  run("up", fixed + "--dltdv-origin 0 --y-up", &up);
  EXPECT_EQ(up["method"]["y_axis"], "up");
  EXPECT_EQ(up["method"]["defaults_used"], json::array());
  // A flag left out is a default even when others are given.
  json partial;
  run("partial", "--mm-per-px 0.5 --y-up", &partial);
  EXPECT_EQ(partial["method"]["defaults_used"], json({"dltdv_origin", "period_s"}));

  const auto series = [&](const char* run_name, const char* col) {
    return SeriesColumn(dir / run_name / "track_series.csv", col);
  };
  const std::vector<double> x0 = series("down", "x_mm"), x1 = series("shifted", "x_mm");
  const std::vector<double> y0 = series("down", "y_up_mm"), y1 = series("shifted", "y_up_mm");
  const std::vector<double> v0 = series("down", "vertical_detrended_mm"),
                            vu = series("up", "vertical_detrended_mm"),
                            yu = series("up", "y_up_mm");
  ASSERT_EQ(x0.size(), 360u);
  ASSERT_EQ(x1.size(), x0.size());
  ASSERT_EQ(vu.size(), v0.size());
  double max_v = 0;
  for (std::size_t i = 0; i < x0.size(); ++i) {
    EXPECT_NEAR(x1[i], x0[i] - 0.5, 1e-6) << i;  // one pixel of 0.5 mm
    EXPECT_NEAR(y1[i], y0[i] + 0.5, 1e-6) << i;  // y down: up = -(y - origin)
    EXPECT_NEAR(yu[i], -y0[i], 1e-6) << i;
    EXPECT_NEAR(vu[i], -v0[i], 1e-6) << i;  // the y flip reverses the vertical displacement
    max_v = std::max(max_v, std::abs(v0[i]));
  }
  EXPECT_GT(max_v, 2.0);  // the wobble is there (6 px = 3 mm)
  // Speed and spread do not depend on the convention.
  for (const char* k : {"speed_mm_s", "vertical_spread_mm"}) {
    EXPECT_NEAR(shifted["groups"]["no_fgc"][k].get<double>(),
                down["groups"]["no_fgc"][k].get<double>(), 1e-6)
        << k;
    EXPECT_NEAR(up["groups"]["no_fgc"][k].get<double>(), down["groups"]["no_fgc"][k].get<double>(),
                1e-6)
        << k;
  }
  const CliRun bad =
      Exec("analyse track --no-fgc '" + (dir / "syn.csv").string() +
           "' --fps 30 --no-plot --dltdv-origin 2 --out '" + (dir / "bad").string() + "'");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.output.find("--dltdv-origin: expected an integer in [0, 1], got 2"),
            std::string::npos)
      << bad.output;
  EXPECT_FALSE(fs::exists(dir / "bad" / "track.json"));
  fs::remove_all(dir);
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
