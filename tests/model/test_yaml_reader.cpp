// util::YamlReader: key paths and lines in messages, typed getters with ranges and units,
// the inf/NaN policy, strict keys, wrong types, syntax errors. Expected messages are
// written out by hand from the documented format "file:line: key.path: what".
#include "fgc/util/yaml_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace fgc::util {
namespace {

YamlReader Parse(const std::string& text) {
  Expected<YamlReader> r = YamlReader::Parse(text, "t.yaml");
  EXPECT_TRUE(r.ok()) << r.status().message();
  return std::move(r).value();
}

template <typename T>
std::string ErrorOf(const Expected<T>& e) {
  EXPECT_FALSE(e.ok());
  EXPECT_EQ(e.status().code(), StatusCode::kInvalidArgument);
  return e.ok() ? "" : e.status().message();
}

TEST(YamlReader, MessagesNameFileLineAndKeyPath) {
  const YamlReader root = Parse(
      "a:\n"
      "  b:\n"
      "    - {c: 1}\n"
      "    - {c: 2}\n"
      "    - {c: -3}\n");
  const YamlReader c = root["a"]["b"][2];
  EXPECT_EQ(c.path(), "a.b[2]");
  EXPECT_EQ(c.line(), 5);
  EXPECT_EQ(ErrorOf(c.Double("c", NumberSpec::Positive())),
            "t.yaml:5: a.b[2].c: expected a positive number, got '-3'");
  // A missing key is reported at the line of the map it is missing from.
  EXPECT_EQ(ErrorOf(root["a"]["b"][1].Double("d")), "t.yaml:4: a.b[1].d: missing required key");
  EXPECT_EQ(root["a"]["b"][1]["d"].line(), 4);
  // The root's own errors have no key path.
  EXPECT_EQ(Parse("- 1\n").RequireMap("a map of keys").message(),
            "t.yaml:1: expected a map of keys, got a list");
  // A block map's line is that of its first key.
  EXPECT_EQ(root["a"].Error("custom").message(), "t.yaml:2: a: custom");
  EXPECT_EQ(root["a"].ErrorAtLine(9, "elsewhere").message(), "t.yaml:9: a: elsewhere");
}

TEST(YamlReader, RangesAndUnits) {
  const YamlReader r = Parse("x: 5\ny: 2.5\nz: 0\nmm: 12\n");
  EXPECT_EQ(*r.Double("x", NumberSpec::Between(0, 10)), 5.0);
  EXPECT_EQ(ErrorOf(r.Double("x", NumberSpec::Between(0, 4))),
            "t.yaml:1: x: expected a number in [0, 4], got '5'");
  EXPECT_EQ(ErrorOf(r.Double("z", NumberSpec::Positive())),
            "t.yaml:3: z: expected a positive number, got '0'");
  EXPECT_EQ(*r.Double("z", NumberSpec::NonNegative()), 0.0);
  EXPECT_EQ(ErrorOf(r.Double("z", NumberSpec::Above(0))),
            "t.yaml:3: z: expected a number > 0, got '0'");
  EXPECT_EQ(ErrorOf(r.Double("y", NumberSpec::AtLeast(3))),
            "t.yaml:2: y: expected a number >= 3, got '2.5'");
  // Units: named in the message, value scaled to SI; a fallback is already SI.
  EXPECT_DOUBLE_EQ(*r.Double("mm", NumberSpec::Positive().Unit("mm", 1e-3)), 0.012);
  EXPECT_EQ(ErrorOf(r.Double("z", NumberSpec::Positive().Unit("mm", 1e-3))),
            "t.yaml:3: z: expected a positive number (mm), got '0'");
  EXPECT_DOUBLE_EQ(*r.DoubleOr("absent", 0.4, NumberSpec::Positive().Unit("mm", 1e-3)), 0.4);
  // A custom expectation replaces the generated text.
  EXPECT_EQ(ErrorOf(r.Double("x", NumberSpec::Between(0, 1).Expect("a fraction"))),
            "t.yaml:1: x: expected a fraction, got '5'");
}

TEST(YamlReader, Integers) {
  const YamlReader r = Parse("n: 3\nf: 2.5\nbig: 1e30\nneg: -1\n");
  EXPECT_EQ(*r.Int("n", NumberSpec::AnyInteger()), 3);
  EXPECT_EQ(ErrorOf(r.Int("f", NumberSpec::AnyInteger())),
            "t.yaml:2: f: expected an integer, got '2.5'");
  // Beyond int: an error, never an overflowing cast.
  EXPECT_EQ(ErrorOf(r.Int("big", NumberSpec::AnyInteger())),
            "t.yaml:3: big: expected an integer, got '1e30'");
  EXPECT_EQ(ErrorOf(r.Int("n", NumberSpec::Integer(1, 2))),
            "t.yaml:1: n: expected an integer in [1, 2], got '3'");
  EXPECT_EQ(ErrorOf(r.Int("n", NumberSpec::Index(3, "joints"))),
            "t.yaml:1: n: expected an index into joints (0..2), got '3'");
  EXPECT_EQ(ErrorOf(r.Int("neg", NumberSpec::Integer(1, 2147483647.0))),
            "t.yaml:4: neg: expected an integer >= 1, got '-1'");
  EXPECT_EQ(*r.IntOr("absent", 12, NumberSpec::Integer(1, 1000)), 12);
}

TEST(YamlReader, InfOnlyWhereAllowedNanNever) {
  const YamlReader r =
      Parse("a: .inf\nb: -.inf\nc: inf\nd: .nan\ne: nan\nf: .NaN\ng: 1e999\nh: +.Inf\ni: NAN\n");
  const double inf = std::numeric_limits<double>::infinity();
  // Not allowed: every spelling of infinity is rejected, and so is overflow.
  EXPECT_EQ(ErrorOf(r.Double("a")), "t.yaml:1: a: expected a finite number, got '.inf'");
  EXPECT_EQ(ErrorOf(r.Double("c", NumberSpec::Positive())),
            "t.yaml:3: c: expected a positive number, got 'inf'");
  EXPECT_EQ(ErrorOf(r.Double("g")), "t.yaml:7: g: expected a finite number, got '1e999'");
  // Allowed (e.g. a stiffness meaning rigid): +inf within the range only.
  const NumberSpec stiffness = NumberSpec::Positive().AllowInf();
  EXPECT_EQ(*r.Double("a", stiffness), inf);
  EXPECT_EQ(*r.Double("c", stiffness), inf);
  EXPECT_EQ(*r.Double("h", stiffness), inf);
  EXPECT_EQ(ErrorOf(r.Double("b", stiffness)),
            "t.yaml:2: b: expected a positive number (or .inf), got '-.inf'");
  EXPECT_EQ(*r.Double("b", NumberSpec::Finite().AllowInf()), -inf);
  // NaN: never, whatever the spec.
  for (const char* k : {"d", "e", "f", "i"}) {
    EXPECT_FALSE(r.Double(k, NumberSpec::Finite().AllowInf()).ok()) << k;
    EXPECT_FALSE(r.Double(k, NumberSpec::AtLeast(-inf).AllowInf()).ok()) << k;
  }
  EXPECT_EQ(ErrorOf(r.Double("d", stiffness)),
            "t.yaml:4: d: expected a positive number (or .inf), got '.nan'");
  // Inside lists too.
  EXPECT_EQ(ErrorOf(Parse("v: [1, .nan, 3]\n").Doubles("v", 3)),
            "t.yaml:1: v[1]: expected a finite number, got '.nan'");
}

TEST(YamlReader, UnknownAndRepeatedKeys) {
  const YamlReader r = Parse("outer:\n  mass_kg: 1\n  lenght_m: 2\n");
  EXPECT_EQ(r["outer"].CheckKeys({"mass_kg", "length_m"}).message(),
            "t.yaml:3: outer.lenght_m: unknown key (allowed: length_m, mass_kg); did you mean "
            "length_m?");
  EXPECT_TRUE(r["outer"].CheckKeys({"mass_kg", "lenght_m"}).ok());
  // Nothing close: no suggestion.
  EXPECT_EQ(Parse("zzzzzz: 1\n").CheckKeys({"mass_kg"}).message(),
            "t.yaml:1: zzzzzz: unknown key (allowed: mass_kg)");
  // yaml-cpp would keep the first of two equal keys silently.
  EXPECT_EQ(Parse("a: 1\nb: 2\na: 3\n").CheckKeys({"a", "b"}).message(),
            "t.yaml:3: a: repeated key (first at line 1); expected each key once");
  EXPECT_EQ(Parse("[1, 2]: x\n").CheckKeys({"a"}).message(),
            "t.yaml:1: expected a key name (a scalar), got a list");
  EXPECT_EQ(Parse("a: 1\n")["a"].RequireKeys({"x"}, "{x: ...}").message(),
            "t.yaml:1: a: expected {x: ...}, got '1'");
}

TEST(YamlReader, WrongTypes) {
  const YamlReader r = Parse("s: text\nl: [1, 2]\nm: {k: 1}\nn:\nb: yes\nt: true\nq: ''\n");
  EXPECT_EQ(ErrorOf(r.Double("s")), "t.yaml:1: s: expected a finite number, got 'text'");
  EXPECT_EQ(ErrorOf(r.Double("l")), "t.yaml:2: l: expected a finite number, got a list");
  EXPECT_EQ(ErrorOf(r.Double("m")), "t.yaml:3: m: expected a finite number, got a map");
  EXPECT_EQ(ErrorOf(r.Double("n")), "t.yaml:4: n: expected a finite number, got nothing");
  EXPECT_EQ(ErrorOf(r.String("l")), "t.yaml:2: l: expected a non-empty string, got a list");
  EXPECT_EQ(ErrorOf(r.String("q")), "t.yaml:7: q: expected a non-empty string, got ''");
  EXPECT_EQ(*r.String("s"), "text");
  EXPECT_EQ(*r.StringOr("absent", "dflt"), "dflt");
  EXPECT_EQ(ErrorOf(r.BoolOr("b", false)), "t.yaml:5: b: expected true or false, got 'yes'");
  EXPECT_TRUE(*r.BoolOr("t", false));
  EXPECT_EQ(ErrorOf(r.Doubles("s", 3)), "t.yaml:1: s: expected a list of 3 numbers, got 'text'");
  EXPECT_EQ(ErrorOf(r.Doubles("l", 3)), "t.yaml:2: l: expected 3 numbers, got 2");
  EXPECT_EQ(r.Doubles("l", 0)->size(), 2u);  // 0: any length
  EXPECT_EQ(ErrorOf(r.NonEmptyList("m", "legs")),
            "t.yaml:3: m: expected a non-empty list of legs, got a map");
  EXPECT_EQ(ErrorOf(Parse("legs: []\n").NonEmptyList("legs", "legs")),
            "t.yaml:1: legs: expected a non-empty list of legs, got a list");
  EXPECT_EQ(ErrorOf(Parse("a: 1\n").NonEmptyList("legs", "legs")),
            "t.yaml:1: legs: expected a non-empty list of legs, got nothing");
  // A scalar looked into is an absent key, not a yaml-cpp exception.
  EXPECT_FALSE(r["s"]["x"].IsDefined());
  EXPECT_EQ(ErrorOf(r["s"].Double("x")), "t.yaml:1: s: expected a map, got 'text'");
  // Long values are cut in messages.
  const std::string longtext(60, 'x');
  EXPECT_EQ(ErrorOf(Parse("v: " + longtext + "\n").Double("v")),
            "t.yaml:1: v: expected a finite number, got '" + std::string(40, 'x') + "...'");
}

TEST(YamlReader, EntriesSequencesAndNesting) {
  const YamlReader r = Parse("q:\n  LF: [1, 2]\n  RF: [3]\nseq:\n  - a\n  - b\n");
  auto entries = r["q"].Entries();
  ASSERT_TRUE(entries.ok());
  ASSERT_EQ(entries->size(), 2u);
  EXPECT_EQ((*entries)[0].first, "LF");
  EXPECT_EQ((*entries)[1].second.path(), "q.RF");
  EXPECT_EQ((*entries)[1].second.line(), 3);
  EXPECT_EQ(ErrorOf((*entries)[1].second.AsDoubles(2)),
            "t.yaml:3: q.RF: expected 2 numbers, got 1");
  EXPECT_EQ(r["seq"].size(), 2u);
  EXPECT_EQ(*r["seq"][1].AsString(), "b");
  EXPECT_EQ(r["seq"][1].line(), 6);
  EXPECT_FALSE(r["seq"][5].IsDefined());
  EXPECT_EQ(r["seq"][5].path(), "seq[5]");
  EXPECT_TRUE(r.Has("q"));
  EXPECT_FALSE(r.Has("nope"));
}

TEST(YamlReader, SyntaxErrorsAndLineEnds) {
  Expected<YamlReader> bad = YamlReader::Parse("a: 1\nb: [1, 2\n", "t.yaml");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().message().rfind("t.yaml:", 0), 0u) << bad.status().message();
  EXPECT_NE(bad.status().message().find(": YAML syntax error: "), std::string::npos);
  // CR-only line ends (classic Mac) are line ends, lines count as such.
  const YamlReader cr = Parse("a: 1\rb: x\r");
  EXPECT_EQ(ErrorOf(cr.Double("b")), "t.yaml:2: b: expected a finite number, got 'x'");
  // An empty document is a null root.
  EXPECT_TRUE(Parse("").IsNull() || !Parse("").IsDefined());
  // Reading a file that is not there names it.
  Expected<YamlReader> missing =
      YamlReader::ReadFile("/nonexistent/x.yaml", "a test file (YAML)", "x.yaml: none");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("x.yaml"), std::string::npos);
}

// The propagation macros return the first error from Status and Expected functions.
Status TwoSteps(const YamlReader& r, double* out) {
  FGC_RETURN_IF_ERROR(r.CheckKeys({"a", "b"}));
  FGC_ASSIGN_OR_RETURN(*out, r.Double("a"));
  FGC_ASSIGN_OR_RETURN(const double b, r.Double("b", NumberSpec::Positive()));
  *out += b;
  return Status::Ok();
}

TEST(YamlReader, PropagationMacros) {
  double v = 0;
  EXPECT_TRUE(TwoSteps(Parse("a: 1\nb: 2\n"), &v).ok());
  EXPECT_EQ(v, 3.0);
  EXPECT_EQ(TwoSteps(Parse("a: 1\nc: 2\n"), &v).message(),
            "t.yaml:2: c: unknown key (allowed: a, b); did you mean a?");
  EXPECT_EQ(TwoSteps(Parse("a: 1\nb: -2\n"), &v).message(),
            "t.yaml:2: b: expected a positive number, got '-2'");
}

}  // namespace
}  // namespace fgc::util
