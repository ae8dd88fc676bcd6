#pragma once
// The one YAML reader of every input file (robot, experiment, scene, board, trial
// manifest). A YamlReader is a position in a parsed document: the node, its key path
// ("legs[1].links[0].length_m") and the file, so every error reads
//   file:line: a.b[2].c: expected ..., got ...
// Errors are returned (Status / Expected), never thrown: yaml-cpp's exceptions are
// caught here and become "file:line: YAML syntax error: ...".
//
// One policy for numbers: NaN is never accepted (in any spelling); infinities only
// where the NumberSpec says AllowInf() (e.g. a robot's stiffness, where .inf means
// rigid). Maps are checked strictly: an unknown or repeated key is an error naming the
// nearest valid key (yaml_keys.h), since a misspelt key would otherwise be ignored.

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "fgc/util/status.h"

namespace fgc::util {

// What a number read from YAML may be: its range (in the file's unit), whether it must
// be an integer, whether infinities are allowed, the file's unit and its factor to SI.
class NumberSpec {
 public:
  static NumberSpec Finite();                           // any finite number
  static NumberSpec Positive();                         // > 0
  static NumberSpec NonNegative();                      // >= 0
  static NumberSpec AtLeast(double min);                // >= min
  static NumberSpec Above(double min);                  // > min
  static NumberSpec Between(double min, double max);    // [min, max]
  static NumberSpec Integer(double min, double max);    // whole number in [min, max]
  static NumberSpec AnyInteger();                       // whole number that fits an int
  static NumberSpec Index(int size, std::string what);  // whole number in [0, size)

  // Infinities within the range are accepted (a positive spec then takes +inf only).
  NumberSpec& AllowInf();
  // `unit` is named in messages; the value read is multiplied by `to_si`.
  NumberSpec& Unit(std::string unit, double to_si = 1.0);
  // Replaces the generated text after "expected " in messages.
  NumberSpec& Expect(std::string text);

  // "a positive number (mm)", "an integer in [1, 1000]", "an index into joints (0..2)".
  std::string Describe() const;
  bool Accepts(double v_file_unit) const;
  double to_si() const { return to_si_; }
  bool integer() const { return integer_; }

 private:
  enum class Kind { kFinite, kPositive, kNonNegative, kRange, kIndex };
  Kind kind_ = Kind::kFinite;
  double min_ = -std::numeric_limits<double>::infinity();
  double max_ = std::numeric_limits<double>::infinity();
  bool min_open_ = false;
  bool integer_ = false;
  bool allow_inf_ = false;
  std::string unit_;
  double to_si_ = 1.0;
  std::string what_;      // Index: what the index is into
  std::string expected_;  // Expect() override
};

class YamlReader {
 public:
  // Parses `text` (from `source`, named in messages). CR-only line ends are read as
  // line ends. A syntax error is "source:line: YAML syntax error: ...".
  static util::Expected<YamlReader> Parse(const std::string& text, const std::string& source);
  // ReadYamlFile (input_file.h: regular file, size limit) + Parse.
  static util::Expected<YamlReader> ReadFile(const std::string& path, const std::string& what,
                                             const std::string& missing_message = "");

  const std::string& source() const { return *source_; }
  // Key path from the document root ("" for the root itself).
  const std::string& path() const { return path_; }
  // 1-based line of this node; for an absent key, the line of the map it is missing from.
  int line() const { return line_; }

  bool IsDefined() const { return node_.IsDefined(); }
  bool IsNull() const { return node_.IsDefined() && node_.IsNull(); }
  bool IsMap() const { return node_.IsMap(); }
  bool IsSequence() const { return node_.IsSequence(); }
  bool IsScalar() const { return node_.IsScalar(); }
  // Elements of a sequence or entries of a map; 0 otherwise.
  std::size_t size() const;
  // The scalar's text ("" when not a scalar).
  std::string Scalar() const;
  // What the node is, for "got ...": 'text' (cut at 40 characters), a list, a map, nothing.
  std::string Got() const;

  // A map's value under `key` (absent -> a node that is not IsDefined(), with this map's
  // line); a sequence's element i. On anything else, an absent node.
  YamlReader operator[](const std::string& key) const;
  YamlReader operator[](std::size_t i) const;
  // Whether a map has `key` (also when its value is null).
  bool Has(const std::string& key) const;
  // A map's entries in file order (keys must be scalars).
  util::Expected<std::vector<std::pair<std::string, YamlReader>>> Entries() const;

  // "source:line: path: what" as an InvalidArgument Status.
  Status Error(const std::string& what) const;
  // The same at another line (e.g. where an earlier duplicate was).
  Status ErrorAtLine(int line, const std::string& what) const;
  // "...: expected <expected>, got <Got()>".
  Status ErrorExpected(const std::string& expected) const;

  // Shape checks. RequireMap's `expected` is the text after "expected ".
  Status RequireMap(const std::string& expected = "a map") const;
  // A map whose keys are all in `allowed`, none repeated.
  Status CheckKeys(const std::vector<std::string>& allowed) const;
  // A map with every key in `allowed` (CheckKeys) and this map; for nested blocks.
  Status RequireKeys(const std::vector<std::string>& allowed,
                     const std::string& expected = "a map") const;

  // This node as a value.
  util::Expected<double> AsDouble(const NumberSpec& spec = NumberSpec::Finite()) const;
  util::Expected<int> AsInt(const NumberSpec& spec) const;
  util::Expected<std::string> AsString() const;  // a non-empty scalar
  util::Expected<bool> AsBool() const;           // true or false
  // A list of `count` numbers (count 0: any length, also empty).
  util::Expected<std::vector<double>> AsDoubles(
      std::size_t count, const NumberSpec& spec = NumberSpec::Finite()) const;

  // A map's value under `key`: "missing required key" when absent.
  util::Expected<YamlReader> Required(const std::string& key) const;
  // A non-empty list under `key`: "expected a non-empty list of <of_what>, got ..." (also
  // when absent: "got nothing").
  util::Expected<YamlReader> NonEmptyList(const std::string& key, const std::string& of_what) const;
  // Required values under `key`.
  util::Expected<double> Double(const std::string& key,
                                const NumberSpec& spec = NumberSpec::Finite()) const;
  util::Expected<int> Int(const std::string& key, const NumberSpec& spec) const;
  util::Expected<std::string> String(const std::string& key) const;
  util::Expected<std::vector<double>> Doubles(const std::string& key, std::size_t count,
                                              const NumberSpec& spec = NumberSpec::Finite()) const;
  // Optional values: `fallback` (already in SI for numbers) when `key` is absent.
  util::Expected<double> DoubleOr(const std::string& key, double fallback,
                                  const NumberSpec& spec = NumberSpec::Finite()) const;
  util::Expected<int> IntOr(const std::string& key, int fallback, const NumberSpec& spec) const;
  util::Expected<std::string> StringOr(const std::string& key, const std::string& fallback) const;
  util::Expected<bool> BoolOr(const std::string& key, bool fallback) const;

 private:
  YamlReader(std::shared_ptr<const std::string> source, YAML::Node node, std::string path,
             int line);
  YamlReader Child(YAML::Node node, std::string path) const;

  std::shared_ptr<const std::string> source_;
  YAML::Node node_;
  std::string path_;
  int line_ = 0;
};

}  // namespace fgc::util

// Loaders propagate with FGC_RETURN_IF_ERROR / FGC_ASSIGN_OR_RETURN (status.h), like all library
// code.
