// The firmware header of `fgc compensate --format c-header` against the CSV table of the same
// command: the header is compiled as C99 (gcc -std=c99 -Wall -Wextra -Werror -pedantic) and as
// C++17 (g++ -Wall -Wextra -Werror) into a program that calls fgc_offsets_at at many t (t < 0,
// t >= period, several periods away, on and next to every sample boundary) and prints the sample
// index and the offsets; the test looks the same t up in the CSV with its own zero-order hold.
// Float tables match within float rounding, int16 tables within FGC_OFFSET_SCALE / 2.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "../cli_runner.h"
#include "../rfc4180.h"

namespace fs = std::filesystem;
using fgc::cli_test::ReadFileText;

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string Shell(const std::string& cmd, int* code) {
  std::string out;
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  if (!p) {
    *code = -1;
    return out;
  }
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int st = ::pclose(p);
  *code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return out;
}

std::string Q(const fs::path& p) { return "'" + p.string() + "'"; }

// The CSV table: per sample its time and the offsets [leg * m + joint] (rad).
struct CsvTable {
  std::vector<double> t_s;
  std::vector<std::vector<double>> dq_rad;
  int values_per_sample = 0;
};

CsvTable ReadTable(const std::string& text) {
  const auto rows = fgc::test_csv::Rfc4180Records(text);
  CsvTable t;
  int m = 0;
  for (const std::string& h : rows.at(0))
    if (h.rfind("dq", 0) == 0) ++m;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const std::size_t k = std::stoul(rows[r][0]);
    if (k == t.t_s.size()) {
      t.t_s.push_back(std::stod(rows[r][1]));
      t.dq_rad.emplace_back();
    }
    for (int j = 0; j < m; ++j) t.dq_rad[k].push_back(std::stod(rows[r][5 + j]));
  }
  t.values_per_sample = static_cast<int>(t.dq_rad.at(0).size());
  return t;
}

// Zero-order hold as the docs state it: tau = t mod period in [0, period), the largest k with
// t_s[k] <= tau, the last sample before t_s[0].
int ReferenceSample(const CsvTable& t, double period_s, double time_s) {
  double tau = std::fmod(time_s, period_s);
  if (tau < 0) tau += period_s;
  int k = static_cast<int>(t.t_s.size()) - 1;
  for (std::size_t i = 0; i < t.t_s.size(); ++i)
    if (t.t_s[i] <= tau) k = static_cast<int>(i);
  return k;
}

// Probe times: on every sample time (only when `exact_boundaries`: the header stores the times
// and the period as float, so a boundary moves by float rounding), 1e-4 s either side, all
// shifted by -2..3 periods; and a few odd ones.
std::vector<double> ProbeTimes(const CsvTable& t, double period_s, bool exact_boundaries) {
  // Whole periods are boundaries too (of sample 0): only where the period is exact in float.
  std::vector<double> times = {0.0, -1e-9, 1e3 * period_s + 0.3};
  if (exact_boundaries) times.insert(times.end(), {period_s, -period_s, 7 * period_s});
  for (int n = -2; n <= 3; ++n)
    for (double ts : t.t_s) {
      for (double d : {-1e-4, 1e-4}) times.push_back(ts + d + n * period_s);
      if (exact_boundaries) times.push_back(ts + n * period_s);
    }
  return times;
}

std::string ProbeProgram(const std::vector<double>& times) {
  std::ostringstream os;
  os << "#include <stdio.h>\n#include \"table.h\"\n"
     << "static const double kTimes[] = {";
  os.precision(17);
  for (std::size_t i = 0; i < times.size(); ++i) os << (i ? ", " : "") << times[i];
  os << "};\n"
     << "#if FGC_OFFSETS_INT16\n#define SCALE ((double)FGC_OFFSET_SCALE)\n#else\n"
     << "#define SCALE 1.0\n#endif\n"
     << "int main(void) {\n"
     << "  fgc_offset_t out[FGC_NUM_LEGS * FGC_NUM_JOINTS];\n"
     << "  unsigned i;\n  int j;\n"
     << "  printf(\"%s %s %d %d %.9g %.9g\\n\", FGC_ROBOT_FILE_SHA256, FGC_TOOL_VERSION,\n"
     << "         FGC_NUM_SAMPLES, FGC_OFFSETS_IN_DEGREES, (double)FGC_PERIOD_S,\n"
     << "         (double)FGC_DUTY_FACTOR);\n"
     << "  for (i = 0; i < sizeof kTimes / sizeof kTimes[0]; ++i) {\n"
     << "    const int k = fgc_offsets_at(kTimes[i], out);\n"
     << "    printf(\"%d\", k);\n"
     << "    for (j = 0; j < FGC_NUM_LEGS * FGC_NUM_JOINTS; ++j) printf(\" %.9g\", out[j] * "
        "SCALE);\n"
     << "    printf(\"\\n\");\n  }\n  return 0;\n}\n";
  return os.str();
}

struct Case {
  std::string name, flags, header_flags;
  double period_s, duty;
  bool exact_boundaries;  // sample times exact in float (multiples of a power of two)
};

void CheckCase(const Case& c) {
  SCOPED_TRACE(c.name);
  const fgc::cli_test::ScratchDir scratch("fw_" + c.name);
  const fs::path& d = scratch.path();
  const std::string robot = std::string(FGC_TEST_DATA_DIR) + "/robots/ef1.yaml";
  const std::string common = "compensate --robot " + Q(robot) + " " + c.flags;
  auto r = fgc::cli_test::Run(common + " --out " + Q(d / "t.csv"));
  ASSERT_EQ(r.code, 0) << r.all();
  r = fgc::cli_test::Run(common + " --format c-header " + c.header_flags + " --out " +
                         Q(d / "table.h"));
  ASSERT_EQ(r.code, 0) << r.all();
  const CsvTable table = ReadTable(ReadFileText(d / "t.csv"));
  const bool degrees = c.header_flags.find("--header-degrees") != std::string::npos;
  const bool int16 = c.header_flags.find("--header-int16") != std::string::npos;
  const double unit = degrees ? 180.0 / kPi : 1.0;
  const double scale = !int16 ? 0.0 : degrees ? 1e-2 : 1e-4;
  const std::vector<double> times = ProbeTimes(table, c.period_s, c.exact_boundaries);
  std::ofstream(d / "probe.c") << ProbeProgram(times);

  int code = 0;
  const std::string sha = Shell("sha256sum " + Q(robot), &code).substr(0, 64);
  ASSERT_EQ(code, 0);
  const std::map<std::string, std::string> compilers = {
      {"C99", "gcc -std=c99 -Wall -Wextra -Werror -pedantic -x c"},
      {"C++17", "g++ -std=c++17 -Wall -Wextra -Werror -x c++"}};
  for (const auto& [lang, cc] : compilers) {
    SCOPED_TRACE(lang);
    const fs::path exe = d / ("probe_" + std::string(lang == "C99" ? "c" : "cpp"));
    std::string out =
        Shell(cc + " -I" + Q(d) + " " + Q(d / "probe.c") + " -o " + Q(exe) + " -lm", &code);
    ASSERT_EQ(code, 0) << out << "\n" << ReadFileText(d / "table.h");
    out = Shell(Q(exe), &code);
    ASSERT_EQ(code, 0) << out;
    std::istringstream lines(out);
    std::string got_sha, version;
    int num_samples = 0, in_degrees = 0;
    double period = 0, duty = 0;
    lines >> got_sha >> version >> num_samples >> in_degrees >> period >> duty;
    EXPECT_EQ(got_sha, sha);
    EXPECT_FALSE(version.empty());
    EXPECT_EQ(num_samples, static_cast<int>(table.t_s.size()));
    EXPECT_EQ(in_degrees, degrees ? 1 : 0);
    EXPECT_NEAR(period, c.period_s, 1e-6);
    EXPECT_NEAR(duty, c.duty, 1e-7);
    int nonzero = 0;
    for (double t : times) {
      int k = -1;
      ASSERT_TRUE(lines >> k) << "t = " << t;
      const int want = ReferenceSample(table, c.period_s, t);
      EXPECT_EQ(k, want) << "t = " << t;
      for (int j = 0; j < table.values_per_sample; ++j) {
        double v = 0;
        ASSERT_TRUE(lines >> v);
        const double expected = table.dq_rad[want][j] * unit;
        const double tol = int16 ? scale / 2 * (1 + 1e-6) : 2e-7 * std::abs(expected) + 1e-30;
        EXPECT_NEAR(v, expected, tol) << "t = " << t << ", value " << j;
        nonzero += expected != 0;
      }
    }
    EXPECT_GT(nonzero, 0) << "a table of zeros tests nothing";
  }
}

}  // namespace

TEST(FirmwareHeader, FloatRadiansMatchTheCsv) {
  CheckCase({"rad", "--gait ambling --period 8 --samples-per-phase 2", "", 8, 0.8125, true});
}

TEST(FirmwareHeader, FloatDegreesMatchTheCsv) {
  CheckCase({"deg", "--gait ambling --period 8 --samples-per-phase 2", "--header-degrees", 8,
             0.8125, true});
}

TEST(FirmwareHeader, Int16RadiansMatchTheCsvWithinHalfAScaleStep) {
  CheckCase({"i16", "--gait ambling --period 8 --samples-per-phase 2", "--header-int16", 8, 0.8125,
             true});
}

TEST(FirmwareHeader, Int16DegreesTrotAtThePapersPeriod) {
  CheckCase({"i16deg", "--gait trot --period 8.04 --samples-per-phase 3",
             "--header-int16 --header-degrees", 8.04, 0.5, false});
}

TEST(FirmwareHeader, OnlineReplayTable) {
  CheckCase({"online", "--gait ambling --period 8 --online --tick 0.5", "", 8, 0.8125, true});
}

TEST(FirmwareHeader, HeaderFlagsNeedTheCHeaderFormat) {
  const fgc::cli_test::ScratchDir scratch("fw_flags");
  for (const char* flag : {"--header-int16", "--header-degrees"}) {
    const auto r = fgc::cli_test::Run(std::string("compensate --gait ambling --period 8 ") + flag +
                                      " --out " + Q(scratch.path() / "t.csv"));
    EXPECT_EQ(r.code, 2) << r.all();
    EXPECT_NE(r.err.find(std::string(flag) + ": only with --format c-header"), std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(scratch.path() / "t.csv"));
  }
}
