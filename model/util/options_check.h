#pragma once
// One shape for every Options::Validate() of the toolkit: the first rule a field breaks, as
// "<field>: expected <rule>, got <value>" (InvalidArgument). Nested options report their path
// ("forces.alpha: ..."). The CLI maps a field back to its flag (cli::ThrowIfInvalidOptions).
//
//   util::Status GaitOptions::Validate() const {
//     return util::OptionsCheck()
//         .Positive("period_s", period_s, "s")
//         .InRange("duty_factor", duty_factor, 0.0, 1.0)
//         .status();
//   }
//
// A passing check allocates nothing (solvers on the control tick validate every call).

#include <cstdint>
#include <string>

#include "fgc/util/status.h"

namespace fgc::util {

class OptionsCheck {
 public:
  // finite and > 0 / >= 0 / any finite value; unit is printed after the rule ("s", "mm", "N").
  OptionsCheck& Positive(const char* field, double value, const char* unit = "");
  OptionsCheck& NonNegative(const char* field, double value, const char* unit = "");
  OptionsCheck& Finite(const char* field, double value, const char* unit = "");
  // > 0, +inf allowed (inf = off).
  OptionsCheck& PositiveOrInf(const char* field, double value, const char* unit = "");
  // lo <= value <= hi (finite bounds; NaN fails).
  OptionsCheck& InRange(const char* field, double value, double lo, double hi,
                        const char* unit = "");
  // Integer fields: value >= min / lo <= value <= hi.
  OptionsCheck& AtLeast(const char* field, std::int64_t value, std::int64_t min);
  OptionsCheck& IntInRange(const char* field, std::int64_t value, std::int64_t lo, std::int64_t hi);
  // Free-form rule: fails with "<field>: expected <expected>, got <got>" when !ok.
  OptionsCheck& That(bool ok, const char* field, const std::string& expected,
                     const std::string& got);
  // A nested options struct's own Validate(): its message gets "<field>." in front.
  OptionsCheck& Nested(const char* field, const Status& nested);

  bool ok() const { return status_.ok(); }
  const Status& status() const& { return status_; }
  Status status() && { return std::move(status_); }
  operator Status() const& { return status_; }         // NOLINT: return the check from Validate()
  operator Status() && { return std::move(status_); }  // NOLINT

 private:
  void Fail(const char* field, const std::string& expected, const std::string& got);
  Status status_;
};

// Shortest round-trip text of a number ("0.05", "-1", "inf", "nan") for messages.
std::string FormatNumber(double value);

}  // namespace fgc::util
