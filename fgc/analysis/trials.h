#pragma once
// Trial outcomes per experimental condition (e.g. FGC 10/10 vs No FGC 3/10
// successful runs) from a small YAML manifest, with Wilson score intervals and,
// for two conditions, Fisher's exact test. Manifest format: docs/analysis.md.

#include <string>
#include <vector>

#include "fgc/util/status.h"

namespace fgc::analysis {

struct TrialCondition {
  std::string name;                // key, e.g. "fgc"
  std::string label;               // for plots, e.g. "FGC" (default: name)
  std::vector<bool> success;       // one entry per trial
  std::vector<std::string> notes;  // per trial, may be empty
};

struct TrialManifest {
  std::string source;
  std::string description;
  std::vector<TrialCondition> conditions;
};

util::Expected<TrialManifest> ReadTrialManifest(const std::string& path);
util::Expected<TrialManifest> ParseTrialManifest(const std::string& yaml_text,
                                                 const std::string& source);

struct ConditionRate {
  std::string name, label;
  int successes = 0, trials = 0;
  double rate = 0;                         // successes / trials
  double wilson_low = 0, wilson_high = 0;  // 95 % Wilson score interval
};

struct TrialSummary {
  std::vector<ConditionRate> conditions;
  // Two-sided Fisher exact test of equal success rates; NaN unless exactly 2 conditions.
  double fisher_p = 0;
  std::string BriefReport() const;
};

// z = normal quantile of the interval (1.96 for 95 %).
TrialSummary SummariseTrials(const TrialManifest& manifest, double z = 1.959963984540054);

// Two-sided Fisher exact p for the 2x2 table [[a, b], [c, d]].
double FisherExactTwoSided(int a, int b, int c, int d);

}  // namespace fgc::analysis
