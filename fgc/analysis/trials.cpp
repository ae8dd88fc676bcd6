#include "fgc/analysis/trials.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "fgc/util/input_file.h"
#include "fgc/util/yaml_reader.h"

namespace fgc::analysis {

namespace {

using util::YamlReader;

bool ParseOutcome(const std::string& s, bool* ok) {
  if (s == "success" || s == "ok" || s == "pass") return *ok = true, true;
  if (s == "failure" || s == "fail" || s == "failed") return *ok = false, true;
  return false;
}

// Free text (description, note): any scalar, also empty; absent or null -> "".
util::Expected<std::string> TextOr(const YamlReader& map, const std::string& key) {
  const YamlReader n = map[key];
  if (!n.IsDefined() || n.IsNull()) return std::string();
  if (!n.IsScalar()) return n.ErrorExpected("a text");
  return n.Scalar();
}

// One trial: an outcome word or {outcome: ..., note: ...}.
util::Status ParseTrial(const YamlReader& t, TrialCondition* tc) {
  const char* expected = "success or failure (or {outcome: ..., note: ...})";
  std::string outcome, note;
  if (t.IsScalar()) {
    outcome = t.Scalar();
  } else if (t.IsMap()) {
    FGC_RETURN_IF_ERROR(t.CheckKeys({"outcome", "note"}));
    FGC_ASSIGN_OR_RETURN(outcome, t.String("outcome"));
    FGC_ASSIGN_OR_RETURN(note, TextOr(t, "note"));
  }
  bool ok = false;
  if (!ParseOutcome(outcome, &ok)) return (t.IsMap() ? t["outcome"] : t).ErrorExpected(expected);
  tc->success.push_back(ok);
  tc->notes.push_back(note);
  return util::Status::Ok();
}

util::Expected<TrialCondition> ParseCondition(const YamlReader& c, std::set<std::string>* names) {
  if (!c.IsMap() || !c.Has("name") || !c.Has("trials"))
    return c.Error("each condition needs 'name' and 'trials' (a list)");
  FGC_RETURN_IF_ERROR(c.CheckKeys({"name", "label", "trials"}));
  TrialCondition tc;
  FGC_ASSIGN_OR_RETURN(tc.name, c.String("name"));
  if (!names->insert(tc.name).second) return c.Error("condition 'name' empty or repeated");
  FGC_ASSIGN_OR_RETURN(tc.label, c.StringOr("label", tc.name));
  const YamlReader trials = c["trials"];
  if (!trials.IsSequence() || trials.size() == 0)
    return trials.ErrorExpected("a non-empty list of trial outcomes");
  for (std::size_t i = 0; i < trials.size(); ++i) FGC_RETURN_IF_ERROR(ParseTrial(trials[i], &tc));
  return tc;
}

}  // namespace

util::Expected<TrialManifest> ParseTrialManifest(const std::string& text,
                                                 const std::string& source) {
  FGC_ASSIGN_OR_RETURN(const YamlReader root, YamlReader::Parse(text, source));
  FGC_RETURN_IF_ERROR(
      root.RequireKeys({"description", "conditions"}, "a map with key 'conditions' (a list)"));
  TrialManifest m;
  m.source = source;
  FGC_ASSIGN_OR_RETURN(m.description, TextOr(root, "description"));
  FGC_ASSIGN_OR_RETURN(const YamlReader conds, root.NonEmptyList("conditions", "conditions"));
  std::set<std::string> names;
  for (std::size_t i = 0; i < conds.size(); ++i) {
    FGC_ASSIGN_OR_RETURN(TrialCondition tc, ParseCondition(conds[i], &names));
    m.conditions.push_back(std::move(tc));
  }
  return m;
}

util::Expected<TrialManifest> ReadTrialManifest(const std::string& path) {
  auto text = util::ReadYamlFile(path, "a trial manifest (YAML)", path + ": cannot open file");
  FGC_RETURN_IF_ERROR(text);
  return ParseTrialManifest(*text, path);
}

double FisherExactTwoSided(int a, int b, int c, int d) {
  const int r1 = a + b, r2 = c + d, c1 = a + c, n = a + b + c + d;
  auto logp = [&](int x) {  // hypergeometric P(first cell = x) with fixed margins
    return std::lgamma(r1 + 1.0) + std::lgamma(r2 + 1.0) + std::lgamma(c1 + 1.0) +
           std::lgamma(n - c1 + 1.0) - std::lgamma(n + 1.0) - std::lgamma(x + 1.0) -
           std::lgamma(r1 - x + 1.0) - std::lgamma(c1 - x + 1.0) - std::lgamma(r2 - c1 + x + 1.0);
  };
  const double p_obs = logp(a);
  double p = 0;
  const int lo = std::max(0, c1 - r2), hi = std::min(r1, c1);
  for (int x = lo; x <= hi; ++x) {
    const double lx = logp(x);
    if (lx <= p_obs + 1e-7) p += std::exp(lx);  // relative tolerance as in R's fisher.test
  }
  return std::min(1.0, p);
}

TrialSummary SummariseTrials(const TrialManifest& m, double z) {
  TrialSummary s;
  for (const TrialCondition& c : m.conditions) {
    ConditionRate r;
    r.name = c.name;
    r.label = c.label;
    r.trials = static_cast<int>(c.success.size());
    for (bool ok : c.success) r.successes += ok ? 1 : 0;
    const double nn = r.trials, p = r.successes / nn;
    r.rate = p;
    const double den = 1 + z * z / nn, centre = (p + z * z / (2 * nn)) / den;
    const double half = z * std::sqrt(p * (1 - p) / nn + z * z / (4 * nn * nn)) / den;
    r.wilson_low = std::max(0.0, centre - half);
    r.wilson_high = std::min(1.0, centre + half);
    s.conditions.push_back(r);
  }
  s.fisher_p = std::nan("");
  if (s.conditions.size() == 2) {
    const ConditionRate &x = s.conditions[0], &y = s.conditions[1];
    s.fisher_p = FisherExactTwoSided(x.successes, x.trials - x.successes, y.successes,
                                     y.trials - y.successes);
  }
  return s;
}

std::string TrialSummary::BriefReport() const {
  std::ostringstream s;
  for (std::size_t i = 0; i < conditions.size(); ++i)
    s << (i ? ", " : "") << conditions[i].label << " " << conditions[i].successes << "/"
      << conditions[i].trials;
  if (!std::isnan(fisher_p)) s << " (Fisher exact p = " << fisher_p << ")";
  return s.str();
}

}  // namespace fgc::analysis
