#include "fgc/util/status.h"

namespace fgc::util {

const char* ToString(StatusCode code) {
  switch (code) {
    case StatusCode::kOk:
      return "ok";
    case StatusCode::kInvalidArgument:
      return "invalid argument";
    case StatusCode::kNotFound:
      return "not found";
    case StatusCode::kUnreachable:
      return "unreachable";
    case StatusCode::kNoConvergence:
      return "no convergence";
    case StatusCode::kInfeasible:
      return "infeasible";
    case StatusCode::kIoError:
      return "i/o error";
  }
  return "unknown";
}

std::string Status::ToString() const {
  if (ok()) return "ok";
  return std::string(util::ToString(code_)) + ": " + message_;
}

}  // namespace fgc::util
