#include "fgc/util/yaml_reader.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "fgc/util/csv.h"
#include "fgc/util/input_file.h"
#include "fgc/util/yaml_keys.h"

namespace fgc::util {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kIntMax = 2147483647.0;  // integers read must fit an int

std::string Num(double v) { return FormatDouble(v, 12); }

// YAML's spellings of infinity (1.2 core schema), plus the plain "inf" robot files took.
bool IsInfText(const std::string& s, double* v) {
  static const char* const kForms[] = {".inf", ".Inf", ".INF", "inf", "Inf", "INF"};
  std::string t = s;
  double sign = 1.0;
  if (!t.empty() && (t[0] == '+' || t[0] == '-')) {
    sign = t[0] == '-' ? -1.0 : 1.0;
    t = t.substr(1);
  }
  for (const char* f : kForms)
    if (t == f) {
      *v = sign * kInf;
      return true;
    }
  return false;
}

// A YAML scalar as a number; false for text that is not one and for NaN in any spelling.
bool ParseYamlNumber(const std::string& s, double* v) {
  if (IsInfText(s, v)) return true;
  double x = 0.0;
  if (!ParseDouble(s, &x) || std::isnan(x)) return false;
  *v = x;
  return true;
}

int LineOf(const YAML::Node& n, int fallback) {
  return n.IsDefined() && n.Mark().line >= 0 ? n.Mark().line + 1 : fallback;
}

}  // namespace

// ---- NumberSpec ------------------------------------------------------------------------

NumberSpec NumberSpec::Finite() { return {}; }

NumberSpec NumberSpec::Positive() {
  NumberSpec s;
  s.kind_ = Kind::kPositive;
  s.min_ = 0.0;
  s.min_open_ = true;
  return s;
}

NumberSpec NumberSpec::NonNegative() {
  NumberSpec s;
  s.kind_ = Kind::kNonNegative;
  s.min_ = 0.0;
  return s;
}

NumberSpec NumberSpec::AtLeast(double min) {
  NumberSpec s;
  s.kind_ = Kind::kRange;
  s.min_ = min;
  return s;
}

NumberSpec NumberSpec::Above(double min) {
  NumberSpec s = AtLeast(min);
  s.min_open_ = true;
  return s;
}

NumberSpec NumberSpec::Between(double min, double max) {
  NumberSpec s = AtLeast(min);
  s.max_ = max;
  return s;
}

NumberSpec NumberSpec::Integer(double min, double max) {
  NumberSpec s = Between(std::max(min, -kIntMax), std::min(max, kIntMax));
  s.integer_ = true;
  return s;
}

NumberSpec NumberSpec::AnyInteger() {
  NumberSpec s = Integer(-kIntMax, kIntMax);
  s.kind_ = Kind::kFinite;
  return s;
}

NumberSpec NumberSpec::Index(int size, std::string what) {
  NumberSpec s = Integer(0, size - 1);
  s.kind_ = Kind::kIndex;
  s.what_ = std::move(what);
  return s;
}

NumberSpec& NumberSpec::AllowInf() {
  allow_inf_ = true;
  return *this;
}

NumberSpec& NumberSpec::Unit(std::string unit, double to_si) {
  unit_ = std::move(unit);
  to_si_ = to_si;
  return *this;
}

NumberSpec& NumberSpec::Expect(std::string text) {
  expected_ = std::move(text);
  return *this;
}

std::string NumberSpec::Describe() const {
  if (!expected_.empty()) return expected_;
  const std::string noun = integer_ ? "integer" : "number";
  std::string s;
  switch (kind_) {
    case Kind::kFinite:
      s = integer_ ? "an integer" : "a finite number";
      break;
    case Kind::kPositive:
      s = "a positive " + noun;
      break;
    case Kind::kNonNegative:
      s = "a non-negative " + noun;
      break;
    case Kind::kIndex:
      return "an index into " + what_ + " (0.." + Num(max_) + ")";
    case Kind::kRange: {
      // An integer's bounds at the ends of int are no bounds to name.
      const bool has_min = std::isfinite(min_) && !(integer_ && min_ <= -kIntMax);
      const bool has_max = std::isfinite(max_) && !(integer_ && max_ >= kIntMax);
      s = (integer_ ? "an " : "a ") + noun;
      if (has_min && has_max)
        s += " in [" + Num(min_) + ", " + Num(max_) + "]";
      else if (has_min)
        s += (min_open_ ? " > " : " >= ") + Num(min_);
      else if (has_max)
        s += " <= " + Num(max_);
      break;
    }
  }
  if (!unit_.empty()) s += " (" + unit_ + ")";
  if (allow_inf_) s += " (or .inf)";
  return s;
}

bool NumberSpec::Accepts(double v) const {
  if (std::isnan(v)) return false;
  if (std::isinf(v) && !allow_inf_) return false;
  if (min_open_ ? !(v > min_) : !(v >= min_)) return false;
  if (!(v <= max_)) return false;
  if (integer_ && (std::isinf(v) || v != std::floor(v))) return false;
  return true;
}

// ---- YamlReader ------------------------------------------------------------------------

YamlReader::YamlReader(std::shared_ptr<const std::string> source, YAML::Node node, std::string path,
                       int line)
    : source_(std::move(source)), node_(std::move(node)), path_(std::move(path)), line_(line) {}

YamlReader YamlReader::Child(YAML::Node node, std::string path) const {
  const int line = LineOf(node, line_);
  return YamlReader(source_, std::move(node), std::move(path), line);
}

util::Expected<YamlReader> YamlReader::Parse(const std::string& text, const std::string& source) {
  // Classic-Mac line ends (CR only) read as one line to yaml-cpp: accept them.
  std::string t = text;
  if (t.find('\r') != std::string::npos && t.find('\n') == std::string::npos)
    std::replace(t.begin(), t.end(), '\r', '\n');
  try {
    YAML::Node root = YAML::Load(t);
    return YamlReader(std::make_shared<const std::string>(source), root, "", LineOf(root, 1));
  } catch (const YAML::Exception& e) {
    return InvalidArgument(source + ":" + std::to_string(std::max(0, e.mark.line) + 1) +
                           ": YAML syntax error: " + e.msg);
  }
}

util::Expected<YamlReader> YamlReader::ReadFile(const std::string& path, const std::string& what,
                                                const std::string& missing_message) {
  FGC_ASSIGN_OR_RETURN(const std::string text, ReadYamlFile(path, what, missing_message));
  return Parse(text, path);
}

std::size_t YamlReader::size() const {
  return node_.IsSequence() || node_.IsMap() ? node_.size() : 0;
}

std::string YamlReader::Scalar() const { return node_.IsScalar() ? node_.Scalar() : ""; }

std::string YamlReader::Got() const {
  if (node_.IsScalar()) {
    // Cut: a message stays one line of sensible length.
    const std::string& s = node_.Scalar();
    return "'" + (s.size() > 40 ? s.substr(0, 40) + "..." : s) + "'";
  }
  if (node_.IsSequence()) return "a list";
  if (node_.IsMap()) return "a map";
  return "nothing";
}

YamlReader YamlReader::operator[](const std::string& key) const {
  const std::string path = path_.empty() ? key : path_ + "." + key;
  if (!node_.IsMap())
    return YamlReader(source_, YAML::Node(YAML::NodeType::Undefined), path, line_);
  // The first entry with this key (CheckKeys rejects repeated keys). A null value has
  // no line of its own (yaml-cpp marks where the next token is): its key's line.
  for (const auto& kv : node_)
    if (kv.first.IsScalar() && kv.first.Scalar() == key)
      return YamlReader(source_, kv.second, path,
                        LineOf(kv.second.IsNull() ? kv.first : kv.second, line_));
  return YamlReader(source_, YAML::Node(YAML::NodeType::Undefined), path, line_);
}

YamlReader YamlReader::operator[](std::size_t i) const {
  const std::string path = path_ + "[" + std::to_string(i) + "]";
  if (!node_.IsSequence() || i >= node_.size())
    return YamlReader(source_, YAML::Node(YAML::NodeType::Undefined), path, line_);
  const YAML::Node& n = node_;
  return Child(n[i], path);
}

bool YamlReader::Has(const std::string& key) const { return (*this)[key].IsDefined(); }

util::Expected<std::vector<std::pair<std::string, YamlReader>>> YamlReader::Entries() const {
  if (Status s = RequireMap(); !s.ok()) return s;
  std::vector<std::pair<std::string, YamlReader>> out;
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) return Child(kv.first, path_).ErrorExpected("a key name (a scalar)");
    const std::string key = kv.first.Scalar();
    out.emplace_back(key, (*this)[key]);
  }
  return out;
}

Status YamlReader::ErrorAtLine(int line, const std::string& what) const {
  std::string m = *source_;
  if (line > 0) m += ":" + std::to_string(line);
  m += ": ";
  if (!path_.empty()) m += path_ + ": ";
  return InvalidArgument(m + what);
}

Status YamlReader::Error(const std::string& what) const { return ErrorAtLine(line_, what); }

Status YamlReader::ErrorExpected(const std::string& expected) const {
  return Error("expected " + expected + ", got " + Got());
}

Status YamlReader::RequireMap(const std::string& expected) const {
  return node_.IsMap() ? Status::Ok() : ErrorExpected(expected);
}

Status YamlReader::CheckKeys(const std::vector<std::string>& allowed) const {
  if (Status s = RequireMap(); !s.ok()) return s;
  std::vector<std::string> sorted = allowed;
  std::sort(sorted.begin(), sorted.end());
  std::map<std::string, int> seen;  // key -> line
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) return Child(kv.first, path_).ErrorExpected("a key name (a scalar)");
    const std::string key = kv.first.Scalar();
    const YamlReader at = Child(kv.first, path_.empty() ? key : path_ + "." + key);
    const std::string m = UnknownKeyMessage(key, sorted);
    if (!m.empty()) return at.Error(m);
    // yaml-cpp keeps both entries of a repeated key and reads the first: as silent as a typo.
    auto [it, inserted] = seen.emplace(key, at.line());
    if (!inserted)
      return at.Error("repeated key (first at line " + std::to_string(it->second) +
                      "); expected each key once");
  }
  return Status::Ok();
}

Status YamlReader::RequireKeys(const std::vector<std::string>& allowed,
                               const std::string& expected) const {
  if (Status s = RequireMap(expected); !s.ok()) return s;
  return CheckKeys(allowed);
}

util::Expected<double> YamlReader::AsDouble(const NumberSpec& spec) const {
  double v = 0.0;
  if (!node_.IsScalar() || !ParseYamlNumber(node_.Scalar(), &v) || !spec.Accepts(v))
    return ErrorExpected(spec.Describe());
  return v * spec.to_si();
}

util::Expected<int> YamlReader::AsInt(const NumberSpec& spec) const {
  FGC_CHECK(spec.integer(), "AsInt needs NumberSpec::Integer or NumberSpec::Index");
  double v = 0.0;
  if (!node_.IsScalar() || !ParseYamlNumber(node_.Scalar(), &v) || !spec.Accepts(v) ||
      !(std::abs(v) <= kIntMax))
    return ErrorExpected(spec.Describe());
  return static_cast<int>(v);
}

util::Expected<std::string> YamlReader::AsString() const {
  if (!node_.IsScalar() || node_.Scalar().empty()) return ErrorExpected("a non-empty string");
  return node_.Scalar();
}

util::Expected<bool> YamlReader::AsBool() const {
  if (node_.IsScalar() && node_.Scalar() == "true") return true;
  if (node_.IsScalar() && node_.Scalar() == "false") return false;
  return ErrorExpected("true or false");
}

util::Expected<std::vector<double>> YamlReader::AsDoubles(std::size_t count,
                                                          const NumberSpec& spec) const {
  if (!node_.IsSequence())
    return ErrorExpected(count ? "a list of " + std::to_string(count) + " numbers"
                               : "a list of numbers");
  if (count && node_.size() != count)
    return Error("expected " + std::to_string(count) + " numbers, got " +
                 std::to_string(node_.size()));
  std::vector<double> v;
  v.reserve(node_.size());
  for (std::size_t i = 0; i < node_.size(); ++i) {
    util::Expected<double> x = (*this)[i].AsDouble(spec);
    if (!x.ok()) return x.status();
    v.push_back(*x);
  }
  return v;
}

util::Expected<YamlReader> YamlReader::Required(const std::string& key) const {
  if (Status s = RequireMap(); !s.ok()) return s;
  YamlReader n = (*this)[key];
  if (!n.IsDefined()) return n.Error("missing required key");
  return n;
}

util::Expected<YamlReader> YamlReader::NonEmptyList(const std::string& key,
                                                    const std::string& of_what) const {
  if (Status s = RequireMap(); !s.ok()) return s;
  const YamlReader n = (*this)[key];
  if (!n.IsSequence() || n.size() == 0) return n.ErrorExpected("a non-empty list of " + of_what);
  return n;
}

util::Expected<double> YamlReader::Double(const std::string& key, const NumberSpec& spec) const {
  util::Expected<YamlReader> n = Required(key);
  if (!n.ok()) return n.status();
  return n->AsDouble(spec);
}

util::Expected<int> YamlReader::Int(const std::string& key, const NumberSpec& spec) const {
  util::Expected<YamlReader> n = Required(key);
  if (!n.ok()) return n.status();
  return n->AsInt(spec);
}

util::Expected<std::string> YamlReader::String(const std::string& key) const {
  util::Expected<YamlReader> n = Required(key);
  if (!n.ok()) return n.status();
  return n->AsString();
}

util::Expected<std::vector<double>> YamlReader::Doubles(const std::string& key, std::size_t count,
                                                        const NumberSpec& spec) const {
  util::Expected<YamlReader> n = Required(key);
  if (!n.ok()) return n.status();
  return n->AsDoubles(count, spec);
}

util::Expected<double> YamlReader::DoubleOr(const std::string& key, double fallback,
                                            const NumberSpec& spec) const {
  const YamlReader n = (*this)[key];
  return n.IsDefined() ? n.AsDouble(spec) : util::Expected<double>(fallback);
}

util::Expected<int> YamlReader::IntOr(const std::string& key, int fallback,
                                      const NumberSpec& spec) const {
  const YamlReader n = (*this)[key];
  return n.IsDefined() ? n.AsInt(spec) : util::Expected<int>(fallback);
}

util::Expected<std::string> YamlReader::StringOr(const std::string& key,
                                                 const std::string& fallback) const {
  const YamlReader n = (*this)[key];
  return n.IsDefined() ? n.AsString() : util::Expected<std::string>(fallback);
}

util::Expected<bool> YamlReader::BoolOr(const std::string& key, bool fallback) const {
  const YamlReader n = (*this)[key];
  return n.IsDefined() ? n.AsBool() : util::Expected<bool>(fallback);
}

}  // namespace fgc::util
