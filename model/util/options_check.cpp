#include "fgc/util/options_check.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace fgc::util {
namespace {

std::string WithUnit(std::string rule, const char* unit) {
  if (unit && *unit) rule += std::string(" ") + unit;
  return rule;
}

}  // namespace

std::string FormatNumber(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buf[32];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, value);
    if (std::strtod(buf, nullptr) == value) break;
  }
  return buf;
}

void OptionsCheck::Fail(const char* field, const std::string& expected, const std::string& got) {
  status_ = InvalidArgument(std::string(field) + ": expected " + expected + ", got " + got);
}

OptionsCheck& OptionsCheck::Positive(const char* field, double value, const char* unit) {
  if (ok() && !(std::isfinite(value) && value > 0))
    Fail(field, WithUnit("a finite value > 0", unit), FormatNumber(value));
  return *this;
}

OptionsCheck& OptionsCheck::NonNegative(const char* field, double value, const char* unit) {
  if (ok() && !(std::isfinite(value) && value >= 0))
    Fail(field, WithUnit("a finite value >= 0", unit), FormatNumber(value));
  return *this;
}

OptionsCheck& OptionsCheck::Finite(const char* field, double value, const char* unit) {
  if (ok() && !std::isfinite(value))
    Fail(field, WithUnit("a finite value", unit), FormatNumber(value));
  return *this;
}

OptionsCheck& OptionsCheck::PositiveOrInf(const char* field, double value, const char* unit) {
  if (ok() && !(value > 0))
    Fail(field, WithUnit("a value > 0 (inf = off)", unit), FormatNumber(value));
  return *this;
}

OptionsCheck& OptionsCheck::InRange(const char* field, double value, double lo, double hi,
                                    const char* unit) {
  if (ok() && !(value >= lo && value <= hi))
    Fail(field, WithUnit("a value in [" + FormatNumber(lo) + ", " + FormatNumber(hi) + "]", unit),
         FormatNumber(value));
  return *this;
}

OptionsCheck& OptionsCheck::AtLeast(const char* field, std::int64_t value, std::int64_t min) {
  if (ok() && value < min)
    Fail(field, "an integer >= " + std::to_string(min), std::to_string(value));
  return *this;
}

OptionsCheck& OptionsCheck::IntInRange(const char* field, std::int64_t value, std::int64_t lo,
                                       std::int64_t hi) {
  if (ok() && (value < lo || value > hi))
    Fail(field, "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]",
         std::to_string(value));
  return *this;
}

OptionsCheck& OptionsCheck::That(bool condition, const char* field, const std::string& expected,
                                 const std::string& got) {
  if (ok() && !condition) Fail(field, expected, got);
  return *this;
}

OptionsCheck& OptionsCheck::Nested(const char* field, const Status& nested) {
  if (ok() && !nested.ok())
    status_ = Status(nested.code(), std::string(field) + "." + nested.message());
  return *this;
}

}  // namespace fgc::util
