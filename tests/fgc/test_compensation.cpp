// Offline FGC tables and the online compensator on the bundled EF-I robot:
// an entry recomputed independently (tests/fgc/reference/table_entry.py),
// --no-fgc gives exact zeros, ZOH lookup, the online compensator equals the
// table at the sampling instants, and no heap allocation in Update().
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <new>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "../cli_runner.h"
#include "../rfc4180.h"
#include "fgc/compensation_table.h"
#include "fgc/compensator.h"
#include "fgc/gait.h"
#include "fgc/model/robot_model.h"
#include "fgc/simulate.h"
#include "fgc/util/units.h"
#include "sweep_reference.h"

// Counting replacement of the global allocation functions (whole binary).
// GCC's mismatched-new-delete heuristic does not know these are the pair.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
static std::atomic<long> g_allocations{0};
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

using namespace fgc;

namespace {
model::RobotModel Robot() {
  return util::ValueOrThrow(model::LoadRobot(std::string(FGC_TEST_DATA_DIR) + "/robots/ef1.yaml"));
}
Gait MakeGait(const model::RobotModel& r, double velocity) {
  GaitOptions o;
  o.body_velocity_mps = velocity;
  std::vector<std::string> names;
  for (const auto& l : r.legs) names.push_back(l.name);
  return util::ValueOrThrow(Gait::Create(o, names, NominalFeet(r)));
}
}  // namespace

TEST(Compensation, TableEntryRecomputedIndependently) {
  model::RobotModel r = Robot();
  Gait g = MakeGait(r, 0.0);  // feet stay at nominal: the script's targets
  CompensationTable t = util::ValueOrThrow(BuildCompensationTable(r, g, {}));
  ASSERT_EQ(t.samples.size(), 8u);
  const TableSample& s = t.samples[4];  // t = 4 s: LF swing phase
  EXPECT_NEAR(s.t_s, 4.0, 1e-12);
  EXPECT_EQ(s.stance.ToString(t.leg_names), "RF,LH,RH");
  // tests/fgc/reference/table_entry.py (numpy QP + DH statics, Newton).
  const double ref[3][3] = {{0.2672861257, 0.0206123635, 0.1363460097},
                            {0.2619382717, 0.0207003616, 0.1334950723},
                            {0.0238517985, -0.0059007172, -0.001531761}};
  const int legs[3] = {r.LegIndex("RF"), r.LegIndex("LH"), r.LegIndex("RH")};
  for (int k = 0; k < 3; ++k) {
    for (int j = 0; j < 3; ++j)
      EXPECT_NEAR(s.legs[legs[k]].dq_rad(j), ref[k][j], 2e-8) << "leg " << k << " joint " << j;
  }
  EXPECT_NEAR(s.legs[legs[0]].force_N.z(), -2.304610327168, 1e-8);
  const int lf = r.LegIndex("LF");
  EXPECT_FALSE(s.legs[lf].stance);
  EXPECT_TRUE(s.legs[lf].dq_rad.isZero(0.0));
  // Compensated commands bring the loaded feet towards the body (+z), by
  // ~15 mm for a leg carrying ~2.3 N (docs/ef1-facts.md §5 rule of thumb).
  const double dz = s.legs[legs[0]].foot_cmd_m.z() - s.legs[legs[0]].foot_rigid_m.z();
  EXPECT_GT(dz, 0.012);
  EXPECT_LT(dz, 0.018);
}

TEST(Compensation, NoFgcGivesExactZeros) {
  model::RobotModel r = Robot();
  Gait g = MakeGait(r, 0.003);
  CompensationTableOptions o;
  o.compensator.enabled = false;
  o.samples_per_phase = 2;
  CompensationTable t = util::ValueOrThrow(BuildCompensationTable(r, g, o));
  ASSERT_EQ(t.samples.size(), 16u);
  for (const TableSample& s : t.samples) {
    for (const TableLegEntry& e : s.legs) {
      for (int j = 0; j < e.dq_rad.size(); ++j) EXPECT_EQ(e.dq_rad(j), 0.0);
      EXPECT_EQ((e.q_cmd_rad - e.q_rigid_rad).cwiseAbs().maxCoeff(), 0.0);
    }
  }
  EXPECT_NE(CompensationTableCHeader(t).find("No FGC"), std::string::npos);
}

TEST(Compensation, ZeroOrderHoldLookup) {
  model::RobotModel r = Robot();
  Gait g = MakeGait(r, 0.003);
  CompensationTable t = util::ValueOrThrow(BuildCompensationTable(r, g, {}));
  EXPECT_EQ(t.SampleAt(0.0), 0);
  EXPECT_EQ(t.SampleAt(1.49), 0);
  EXPECT_EQ(t.SampleAt(1.5), 1);
  EXPECT_EQ(t.SampleAt(7.9), 7);
  EXPECT_EQ(t.SampleAt(8.2), 0);
  EXPECT_EQ(t.SampleAt(-0.1), 7);
}

TEST(Compensation, FormatsCarryTheTable) {
  model::RobotModel r = Robot();
  Gait g = MakeGait(r, 0.003);
  CompensationTable t = util::ValueOrThrow(BuildCompensationTable(r, g, {}));
  const std::string csv = CompensationTableCsv(t);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "sample,t_s,phase,leg,stance,dq1_rad,dq2_rad,dq3_rad,q_rigid1_rad,q_rigid2_rad,"
            "q_rigid3_rad,q_cmd1_rad,q_cmd2_rad,q_cmd3_rad,fx_N,fy_N,fz_N,foot_rigid_x_m,"
            "foot_rigid_y_m,foot_rigid_z_m,foot_cmd_x_m,foot_cmd_y_m,foot_cmd_z_m");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 8 * 4);
  const std::string h = CompensationTableCHeader(t);
  EXPECT_NE(h.find("#define FGC_NUM_SAMPLES 8"), std::string::npos);
  EXPECT_NE(h.find("static const float fgc_dq_rad[FGC_NUM_SAMPLES][FGC_NUM_LEGS][FGC_NUM_JOINTS]"),
            std::string::npos);
  EXPECT_NE(CompensationTableJson(t).find("\"samples\""), std::string::npos);
}

TEST(Compensation, Int16HeaderRefusesAnOffsetOutOfRange) {
  model::RobotModel r = Robot();
  CompensationTable t = util::ValueOrThrow(BuildCompensationTable(r, MakeGait(r, 0.003), {}));
  CHeaderOptions o;
  o.int16 = true;
  ASSERT_TRUE(CompensationTableCHeader(t, o).ok());
  t.samples[2].legs[1].dq_rad(2) = 3.3;  // beyond 32767 * 1e-4 rad
  const auto h = CompensationTableCHeader(t, o);
  ASSERT_FALSE(h.ok());
  EXPECT_NE(h.status().message().find("sample 2, leg " + t.leg_names[1] + ", joint 3"),
            std::string::npos)
      << h.status().message();
  o.degrees = true;  // 189 deg fits at 1e-2 deg per count
  EXPECT_TRUE(CompensationTableCHeader(t, o).ok());
}

TEST(OnlineCompensator, EqualsOfflineTableAtSamplingInstants) {
  model::RobotModel r = Robot();
  Gait g = MakeGait(r, 0.003);
  CompensationTableOptions o;
  o.samples_per_phase = 2;
  CompensationTable t = util::ValueOrThrow(BuildCompensationTable(r, g, o));
  // Run the online compensator tick by tick (20 Hz) through the cycle, warm
  // starting from tick to tick; at the sampling instants it must reproduce
  // the table.
  OnlineCompensator comp(r);
  LegVectors feet = ZeroLegVectors();
  std::vector<double> instants = g.SamplingInstants(2);
  // Ticks at 40 Hz merged with the sampling instants (some fall between ticks).
  std::vector<std::pair<double, int>> times;  // (t, sample index or -1)
  for (int tick = 0; tick < 320; ++tick) times.push_back({tick * 0.025, -1});
  for (std::size_t k = 0; k < instants.size(); ++k)
    times.push_back({instants[k], static_cast<int>(k)});
  std::sort(times.begin(), times.end());
  int matched = 0;
  for (const auto& [time, sample] : times) {
    g.Feet(time, &feet);
    CompensatorSummary s = comp.Update(g.Stance(time), feet);
    ASSERT_TRUE(s.converged) << s.BriefReport();
    if (sample < 0) continue;
    const TableSample& ts = t.samples[sample];
    for (int i = 0; i < r.num_legs(); ++i) {
      EXPECT_LT((comp.command(i).dq_rad - ts.legs[i].dq_rad).cwiseAbs().maxCoeff(), 1e-9)
          << "sample " << sample << " leg " << i;
      EXPECT_EQ(comp.command(i).stance, ts.legs[i].stance);
    }
    ++matched;
  }
  EXPECT_EQ(matched, 16);
}

// Warm starts only change where Newton starts: tick by tick through a gait cycle,
// a warm-started compensator and one reset before every tick (cold: QP, IK and
// statics from scratch) give the same commands and forces. Two equilibria that
// both pass the default tolerances (1e-11 m, 1e-9 N) differ by up to 1.3e-10 rad
// on this gait (on main too); a 1e-11 N balance tolerance brings that below 1e-10.
TEST(OnlineCompensator, WarmAndColdStartsAgree) {
  model::RobotModel r = Robot();
  Gait g = MakeGait(r, 0.003);
  CompensatorOptions o;
  o.statics.tolerance_N = 1e-11;
  OnlineCompensator warm(r, o), cold(r, o);
  LegVectors feet = ZeroLegVectors();
  for (int tick = 0; tick < 320; ++tick) {
    const double t = tick * 0.025;
    g.Feet(t, &feet);
    const CompensatorSummary sw = warm.Update(g.Stance(t), feet);
    cold.Reset();
    const CompensatorSummary sc = cold.Update(g.Stance(t), feet);
    ASSERT_TRUE(sw.converged) << sw.BriefReport();
    ASSERT_TRUE(sc.converged) << sc.BriefReport();
    EXPECT_LT(sw.max_statics_residual_m, 1e-10);
    EXPECT_LT(sc.max_statics_residual_m, 1e-10);
    for (int i = 0; i < r.num_legs(); ++i) {
      const LegCommand &a = warm.command(i), &b = cold.command(i);
      ASSERT_EQ(a.stance, b.stance) << "tick " << tick << " leg " << i;
      EXPECT_LT((a.q_cmd_rad - b.q_cmd_rad).cwiseAbs().maxCoeff(), 1e-10)
          << "tick " << tick << " leg " << i;
      EXPECT_LT((a.q_rigid_rad - b.q_rigid_rad).cwiseAbs().maxCoeff(), 1e-10);
      EXPECT_LT((a.force_N - b.force_N).cwiseAbs().maxCoeff(), 1e-9);
    }
  }
}

TEST(OnlineCompensator, NoHeapAllocationInSteadyState) {
  model::RobotModel r = Robot();
  Gait g = MakeGait(r, 0.003);
  OnlineCompensator comp(r);
  LegVectors feet = ZeroLegVectors();
  // Warm up over a whole cycle (every stance set once).
  for (int tick = 0; tick < 160; ++tick) {
    g.Feet(tick * 0.05, &feet);
    ASSERT_TRUE(comp.Update(g.Stance(tick * 0.05), feet).converged);
  }
  long before = g_allocations.load();
  for (int tick = 160; tick < 320; ++tick) {
    const double t = tick * 0.05;
    g.Feet(t, &feet);
    CompensatorSummary s = comp.Update(g.Stance(t), feet);
    if (!s.converged) FAIL() << s.BriefReport();
  }
  EXPECT_EQ(g_allocations.load() - before, 0) << "heap allocations in 160 Update() calls";
  // The counter works: a vector allocates.
  before = g_allocations.load();
  std::vector<double>* v = new std::vector<double>(10);
  delete v;
  EXPECT_GE(g_allocations.load() - before, 1);
}

TEST(OnlineCompensator, NoFgcCommandsAreRigidIk) {
  model::RobotModel r = Robot();
  Gait g = MakeGait(r, 0.003);
  CompensatorOptions o;
  o.enabled = false;
  OnlineCompensator comp(r, o);
  LegVectors feet = ZeroLegVectors();
  g.Feet(4.2, &feet);
  ASSERT_TRUE(comp.Update(g.Stance(4.2), feet).converged);
  for (int i = 0; i < r.num_legs(); ++i) {
    EXPECT_TRUE(comp.command(i).dq_rad.isZero(0.0));
    EXPECT_EQ(comp.command(i).q_cmd_rad, comp.command(i).q_rigid_rad);
  }
}

// The compensator owns (shares) its robot: built from a temporary, or from a shared robot the
// caller then drops, it still updates (it used to keep a pointer to the caller's object, which
// dangled; ASan reports that as a heap-use-after-free) and matches one built from a live robot.
TEST(OnlineCompensator, OwnsItsRobotSoATemporaryDoesNotDangle) {
  const model::RobotModel r = Robot();
  const Gait g = MakeGait(r, 0.003);
  OnlineCompensator reference(r);
  OnlineCompensator from_temporary(Robot());  // the temporary is gone after this line
  auto shared = std::make_shared<model::RobotModel>(Robot());
  OnlineCompensator from_shared(shared);
  EXPECT_EQ(&from_shared.robot(), shared.get());  // shared, not copied
  shared.reset();                                 // the compensator keeps it alive
  std::vector<OnlineCompensator> moved;
  moved.push_back(OnlineCompensator(Robot()));  // moved and copied while the vector grows
  moved.push_back(moved.front());
  LegVectors feet = ZeroLegVectors();
  for (int tick = 0; tick < 40; ++tick) {
    const double t = tick * 0.2;
    g.Feet(t, &feet);
    const StanceSet st = g.Stance(t);
    ASSERT_TRUE(reference.Update(st, feet).converged);
    for (OnlineCompensator* c : {&from_temporary, &from_shared, &moved[0], &moved[1]}) {
      ASSERT_TRUE(c->Update(st, feet).converged) << "tick " << tick;
      for (int i = 0; i < r.num_legs(); ++i)
        EXPECT_EQ(c->command(i).q_cmd_rad, reference.command(i).q_cmd_rad) << "leg " << i;
    }
  }
  EXPECT_EQ(from_temporary.robot().name, r.name);
}

TEST(Simulation, FgcRemovesPredictedTiltWhenBalanceIsExact) {
  model::RobotModel r = Robot();
  Gait g = MakeGait(r, 0.0);
  SimulationOptions o;
  o.tick_s = 0.5;
  o.table.compensator.forces.SetScalarS(1e5);  // QP balance residual ~1e-4
  // The model statics can stall at ~1e-7 N balance with these forces (its
  // default asks 1e-9 N); 1e-6 N is far below what moves the body.
  o.table.compensator.statics.tolerance_N = 1e-6;
  SimulationResult res = util::ValueOrThrow(SimulateGait(r, g, o));
  ASSERT_EQ(res.rows.size(), 16u);
  const double deg = util::kRadPerDeg;
  EXPECT_GT(res.roll_p2p_rad[0], 5 * deg);  // No FGC: the body rocks by degrees
  EXPECT_GT(res.pitch_p2p_rad[0], 5 * deg);
  EXPECT_LT(res.roll_p2p_rad[1], 0.05 * deg);  // FGC: flat
  EXPECT_LT(res.pitch_p2p_rad[1], 0.05 * deg);
  EXPECT_LT(res.com_z_p2p_m[1], 1e-4);
}

// fgc_enabled = false (`fgc simulate --no-fgc`): the No-FGC prediction is the one of a full
// run, and the FGC columns and peak-to-peak values repeat it.
TEST(Simulation, FgcDisabledRepeatsTheNoFgcPrediction) {
  model::RobotModel r = Robot();
  Gait g = MakeGait(r, 0.003);
  SimulationOptions o;
  o.tick_s = 1.0;
  const SimulationResult both = util::ValueOrThrow(SimulateGait(r, g, o));
  o.fgc_enabled = false;
  const SimulationResult off = util::ValueOrThrow(SimulateGait(r, g, o));
  ASSERT_EQ(off.rows.size(), both.rows.size());
  ASSERT_FALSE(off.rows.empty());
  for (std::size_t k = 0; k < off.rows.size(); ++k) {
    EXPECT_EQ(off.rows[k].rpy_rad[0], both.rows[k].rpy_rad[0]) << k;
    EXPECT_EQ(off.rows[k].com_offset_m[0], both.rows[k].com_offset_m[0]) << k;
    EXPECT_EQ(off.rows[k].rpy_rad[1], off.rows[k].rpy_rad[0]) << k;
    EXPECT_EQ(off.rows[k].com_offset_m[1], off.rows[k].com_offset_m[0]) << k;
  }
  EXPECT_EQ(off.roll_p2p_rad[0], both.roll_p2p_rad[0]);
  EXPECT_EQ(off.roll_p2p_rad[1], off.roll_p2p_rad[0]);
  EXPECT_EQ(off.pitch_p2p_rad[1], off.pitch_p2p_rad[0]);
  EXPECT_EQ(off.com_z_p2p_m[1], off.com_z_p2p_m[0]);
  EXPECT_NE(both.roll_p2p_rad[1], both.roll_p2p_rad[0]);  // a full run does compensate
  const nlohmann::json j = ToJson(off);
  EXPECT_EQ(j["fgc"], j["no_fgc"]);
  EXPECT_DOUBLE_EQ(j["no_fgc"]["roll_p2p_deg"].get<double>(),
                   off.roll_p2p_rad[0] * util::kDegPerRad);
}

namespace {

// Output of /bin/sh `cmd` (stdout and stderr); *code = its exit status.
std::string Shell(const std::string& cmd, int* code) {
  std::string out;
  if (FILE* p = ::popen((cmd + " 2>&1").c_str(), "r")) {
    char buf[4096];
    while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
    const int st = ::pclose(p);
    *code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  } else {
    *code = -1;
  }
  return out;
}

std::string Hex(const std::string& s) {
  std::string out;
  char b[4];
  for (unsigned char c : s) {
    std::snprintf(b, sizeof b, "%02x", c);
    out += b;
  }
  return out;
}

// Identifiers of C source text outside string/char literals and numbers (after `cc -E`, which
// already dropped the comments).
std::set<std::string> Identifiers(const std::string& c) {
  std::set<std::string> ids;
  for (std::size_t i = 0; i < c.size();) {
    const char ch = c[i];
    if (ch == '"' || ch == '\'') {
      for (++i; i < c.size() && c[i] != ch; ++i)
        if (c[i] == '\\') ++i;
      ++i;
    } else if (std::isdigit(static_cast<unsigned char>(ch)) ||
               (ch == '.' && i + 1 < c.size() &&
                std::isdigit(static_cast<unsigned char>(c[i + 1])))) {
      while (i < c.size() &&
             (std::isalnum(static_cast<unsigned char>(c[i])) || c[i] == '.' ||
              ((c[i] == '-' || c[i] == '+') && (c[i - 1] == 'e' || c[i - 1] == 'E'))))
        ++i;
    } else if (std::isalpha(static_cast<unsigned char>(ch)) || ch == '_') {
      std::size_t e = i;
      while (e < c.size() && (std::isalnum(static_cast<unsigned char>(c[e])) || c[e] == '_')) ++e;
      ids.insert(c.substr(i, e - i));
      i = e;
    } else {
      ++i;
    }
  }
  return ids;
}

}  // namespace

TEST(Compensation, HostileNamesBuiltInCodeGiveAHarmlessHeaderCsvAndJson) {
  // The loader refuses such names (tests/cli: Reliability.RobotNamesMustBeIdentifiers); a
  // RobotModel built in code does not pass the loader, so the writers escape/quote anyway.
  model::RobotModel r = Robot();
  r.name = "*/ #include \"/etc/passwd\" /*";
  const std::vector<std::string> names = {
      "LF\", \"X\"}; int pwned = 1; static const char* q[] = {\"",
      "RF\\",                                             // a backslash before the closing quote
      "LH?\?/\n#define FGC_NUM_LEGS 99\n/* 7",            // trigraph, line break, directive
      "RH\x1b[2J \xc3\xa9 */ int pwned2; /*,\"x\"\r\n"};  // ESC, UTF-8, comment end, CSV specials
  for (int i = 0; i < r.num_legs(); ++i) r.legs[i].name = names[i];
  const CompensationTable t = util::ValueOrThrow(BuildCompensationTable(r, MakeGait(r, 0.003), {}));

  // CSV: every record 23 fields, the leg column is the name.
  const auto rows = test_csv::Rfc4180Records(CompensationTableCsv(t));
  ASSERT_EQ(rows.size(), 1u + 8 * 4);
  for (std::size_t k = 1; k < rows.size(); ++k) {
    ASSERT_EQ(rows[k].size(), rows[0].size()) << "record " << k;
    EXPECT_EQ(rows[k][3], names[(k - 1) % 4]) << "record " << k;
  }
  // JSON: the names round-trip.
  const nlohmann::json j = nlohmann::json::parse(CompensationTableJson(t));
  EXPECT_EQ(j["robot"], r.name);
  EXPECT_EQ(j["legs"].get<std::vector<std::string>>(), names);

  // C header: compiles, declares only its own arrays, and holds the names exactly.
  const std::string header = CompensationTableCHeader(t);
  int code = 0;
  Shell("cc --version", &code);
  if (code != 0) GTEST_SKIP() << "no C compiler (cc) to compile the header with";
  const cli_test::ScratchDir scratch("header");  // removed at scope exit, also on failure
  const std::filesystem::path& dir = scratch.path();
  std::ofstream(dir / "table.h") << header;
  std::ofstream(dir / "main.c") << "#include <stdio.h>\n#include \"table.h\"\n"
                                   "int main(void) {\n  printf(\"%d\\n\", FGC_NUM_LEGS);\n"
                                   "  for (int i = 0; i < FGC_NUM_LEGS; ++i) {\n"
                                   "    for (const char* p = fgc_leg_names[i]; *p; ++p) "
                                   "printf(\"%02x\", (unsigned char)*p);\n"
                                   "    printf(\"\\n\");\n  }\n  return (int)(fgc_t_s[0] + "
                                   "fgc_stance[0][0] + fgc_dq_rad[0][0][0]);\n}\n";
  const std::string d = "'" + dir.string() + "'";
  std::string out = Shell("cc -fsyntax-only -Wall -Werror " + d + "/main.c", &code);
  EXPECT_EQ(code, 0) << out << "\n" << header;
  // What <math.h> (for fmod) brings is allowed; beyond it only the header's own names.
  std::ofstream(dir / "math_only.h") << "#include <math.h>\n";
  out = Shell("cc -E -P -x c " + d + "/math_only.h", &code);
  ASSERT_EQ(code, 0) << out;
  std::set<std::string> allowed = Identifiers(out);
  out = Shell("cc -E -P -x c " + d + "/table.h", &code);
  ASSERT_EQ(code, 0) << out;
  for (const char* id : {"static",  "const",      "char",       "float",        "unsigned",
                         "int",     "double",     "typedef",    "inline",       "if",
                         "else",    "while",      "for",        "return",       "fgc_leg_names",
                         "fgc_t_s", "fgc_stance", "fgc_dq_rad", "fgc_offset_t", "fgc_offsets_at",
                         "t_s",     "out",        "tau",        "lo",           "hi",
                         "mid",     "k",          "leg",        "joint",        "fmod"})
    allowed.insert(id);
  for (const std::string& id : Identifiers(out))
    EXPECT_TRUE(allowed.count(id)) << "the header declares or uses '" << id << "':\n" << out;
  out = Shell("cc -std=c99 -o " + d + "/main " + d + "/main.c && " + d + "/main", &code);
  std::string expected = "4\n";
  for (const std::string& n : names) expected += Hex(n) + "\n";
  EXPECT_EQ(out, expected);
}

TEST(Compensation, SweepCsvQuotesLegNames) {
  const auto rows =
      test_csv::Rfc4180Records(SweepCsv({{1, 0, "a,\"b\"", 0, 0}, {1, 0, "c", 0, 0}}));
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[1].size(), rows[0].size());
  EXPECT_EQ(rows[1][2], "a,\"b\"");
  EXPECT_EQ(rows[2][2], "c");
}

// SweepCompensation against an independent computation (tests/fgc/sweep_reference.h,
// from tests/fgc/reference/sweep.py): every row's D_m, leg, dz and fz. Tolerances:
// the reference is exact to ~1e-10 mm / 1e-10 N as printed; the C++ inverse
// statics stops at 1e-11 m.
TEST(Compensation, SweepMatchesIndependentComputation) {
  SweepOptions o;
  o.s_values = {10.0, 500.0};
  o.num_points = 5;
  const std::vector<SweepRow> rows = util::ValueOrThrow(SweepCompensation(Robot(), o));
  const std::size_t n =
      sizeof(fgc::testing::kSweepReference) / sizeof(fgc::testing::kSweepReference[0]);
  ASSERT_EQ(rows.size(), n);
  for (std::size_t k = 0; k < n; ++k) {
    const fgc::testing::SweepReferenceRow& ref = fgc::testing::kSweepReference[k];
    EXPECT_EQ(rows[k].s, ref.s) << k;
    EXPECT_NEAR(rows[k].dm_m * 1e3, ref.dm_mm, 1e-12) << k;
    EXPECT_EQ(rows[k].leg, ref.leg) << k;
    EXPECT_NEAR(rows[k].dz_m * 1e3, ref.dz_mm, 1e-7) << k << " " << ref.leg;
    EXPECT_NEAR(rows[k].fz_N, ref.fz_N, 1e-8) << k << " " << ref.leg;
  }
}
