#include "fgc/analysis/trials.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "model/util/input_file.h"

namespace fgc::analysis {

namespace {

std::string Where(const std::string& source, const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.line >= 0 ? source + ":" + std::to_string(m.line + 1) : source;
}

bool ParseOutcome(const std::string& s, bool* ok) {
  if (s == "success" || s == "ok" || s == "pass") return *ok = true, true;
  if (s == "failure" || s == "fail" || s == "failed") return *ok = false, true;
  return false;
}

}  // namespace

util::Expected<TrialManifest> ParseTrialManifest(const std::string& text,
                                                 const std::string& source) {
  TrialManifest m;
  m.source = source;
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    return util::InvalidArgument(source + ":" + std::to_string(e.mark.line + 1) +
                                 ": YAML syntax error: " + e.msg);
  }
  if (!root.IsMap() || !root["conditions"])
    return util::InvalidArgument(source + ": expected a map with key 'conditions' (a list)");
  if (root["description"]) m.description = root["description"].as<std::string>("");
  const YAML::Node conds = root["conditions"];
  if (!conds.IsSequence() || conds.size() == 0)
    return util::InvalidArgument(Where(source, conds) + ": 'conditions' must be a non-empty list");
  std::set<std::string> names;
  for (const YAML::Node& c : conds) {
    if (!c.IsMap() || !c["name"] || !c["trials"])
      return util::InvalidArgument(Where(source, c) +
                                   ": each condition needs 'name' and 'trials' (a list)");
    TrialCondition tc;
    tc.name = c["name"].as<std::string>("");
    if (tc.name.empty() || !names.insert(tc.name).second)
      return util::InvalidArgument(Where(source, c) + ": condition 'name' empty or repeated");
    tc.label = c["label"] ? c["label"].as<std::string>(tc.name) : tc.name;
    const YAML::Node trials = c["trials"];
    if (!trials.IsSequence() || trials.size() == 0)
      return util::InvalidArgument(Where(source, trials) + ": condition '" + tc.name +
                                   "': 'trials' must be a non-empty list");
    for (const YAML::Node& t : trials) {
      std::string outcome, note;
      if (t.IsScalar()) {
        outcome = t.as<std::string>();
      } else if (t.IsMap() && t["outcome"]) {
        outcome = t["outcome"].as<std::string>("");
        if (t["note"]) note = t["note"].as<std::string>("");
      }
      bool ok = false;
      if (!ParseOutcome(outcome, &ok))
        return util::InvalidArgument(
            Where(source, t) + ": condition '" + tc.name + "': trial outcome '" + outcome +
            "': expected success or failure (or {outcome: ..., note: ...})");
      tc.success.push_back(ok);
      tc.notes.push_back(note);
    }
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
