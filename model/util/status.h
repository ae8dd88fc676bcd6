#pragma once
// Recoverable failures as values (bad file, unreachable target, no convergence).
// Programmer errors (wrong sizes, violated preconditions) throw std::logic_error
// or abort instead; see FGC_CHECK.

#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

namespace fgc::util {

enum class StatusCode {
  kOk = 0,
  kInvalidArgument,  // malformed input (file contents, flags)
  kNotFound,         // missing file / key / tag
  kUnreachable,      // kinematic target outside the workspace
  kNoConvergence,    // an iterative solver stopped without meeting its tolerance
  kInfeasible,       // constraints cannot be met (e.g. force bounds too tight)
  kIoError,          // read/write failure
};

const char* ToString(StatusCode code);

class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}
  static Status Ok() { return {}; }
  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }
  // "<code>: <message>", or "ok".
  std::string ToString() const;

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

inline Status InvalidArgument(std::string m) {
  return {StatusCode::kInvalidArgument, std::move(m)};
}
inline Status NotFound(std::string m) { return {StatusCode::kNotFound, std::move(m)}; }
inline Status IoError(std::string m) { return {StatusCode::kIoError, std::move(m)}; }

// A value or the reason there is none (a small std::expected for C++17).
template <typename T>
class [[nodiscard]] Expected {
 public:
  Expected(T value) : value_(std::move(value)) {}         // NOLINT: implicit by design
  Expected(Status status) : status_(std::move(status)) {  // NOLINT
    if (status_.ok())
      throw std::logic_error("Expected constructed from an ok Status without value");
  }
  bool ok() const { return value_.has_value(); }
  explicit operator bool() const { return ok(); }
  const Status& status() const { return status_; }
  T& value() & {
    Require();
    return *value_;
  }
  const T& value() const& {
    Require();
    return *value_;
  }
  T&& value() && {
    Require();
    return std::move(*value_);
  }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

 private:
  void Require() const {
    if (!value_) throw std::logic_error("Expected::value() on error: " + status_.ToString());
  }
  std::optional<T> value_;
  Status status_;
};

// The error of a Status or an Expected (ok for a value); lets FGC_RETURN_IF_ERROR take either.
inline const Status& StatusOf(const Status& s) { return s; }
template <typename T>
const Status& StatusOf(const Expected<T>& e) {
  return e.status();
}

// For the CLI edge only (cli/): library code returns Status / Expected and never throws for a
// recoverable failure. The CLI turns a failure into this exception; main() reports its message
// (which already names file/line/key) and exits 1.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// CLI edge: unwraps an Expected or throws util::Error with its message.
template <typename T>
T ValueOrThrow(Expected<T>&& e) {
  if (!e.ok()) throw Error(e.status().message());
  return std::move(e).value();
}
// CLI edge: throws util::Error with the message of a failed Status.
inline void ThrowIfError(const Status& s) {
  if (!s.ok()) throw Error(s.message());
}

}  // namespace fgc::util

// Precondition check for programmer errors: throws std::logic_error with the
// location so tests can see it and the CLI reports it loudly. The file's name only
// (__FILE_NAME__, GCC 12 / clang 9): no build-machine path ends up in the binaries.
#ifdef __FILE_NAME__
#define FGC_SOURCE_FILE_NAME __FILE_NAME__
#else
#define FGC_SOURCE_FILE_NAME __FILE__
#endif
#define FGC_CHECK(cond, msg)                                                                      \
  do {                                                                                            \
    if (!(cond))                                                                                  \
      throw std::logic_error(std::string(FGC_SOURCE_FILE_NAME) + ":" + std::to_string(__LINE__) + \
                             ": check failed: " #cond ": " + std::string(msg));                   \
  } while (0)

// Error propagation without hand-written `if (!s.ok()) return s;`.
//
// FGC_RETURN_IF_ERROR(expr): evaluates `expr` (a Status or an Expected<T>) once; if it failed,
// returns its Status from the enclosing function (which returns Status or Expected<U>).
//   FGC_RETURN_IF_ERROR(options.Validate());
//   FGC_RETURN_IF_ERROR(util::WriteFileAtomic(path, text));
#define FGC_RETURN_IF_ERROR(expr)                                        \
  do {                                                                   \
    const auto& fgc_status_or_ = (expr);                                 \
    if (!::fgc::util::StatusOf(fgc_status_or_).ok())                     \
      return ::fgc::util::Status(::fgc::util::StatusOf(fgc_status_or_)); \
  } while (0)

// FGC_ASSIGN_OR_RETURN(lhs, expr): evaluates `expr` (an Expected<T>) once; on failure returns
// its Status from the enclosing function, otherwise moves the value into `lhs`, which may be a
// declaration. Expands to several statements: do not use it as the body of an unbraced if/for.
//   FGC_ASSIGN_OR_RETURN(const int cx, table.Require("x"));
//   FGC_ASSIGN_OR_RETURN(robot, model::LoadRobot(path));
#define FGC_ASSIGN_OR_RETURN(lhs, expr) \
  FGC_ASSIGN_OR_RETURN_IMPL_(FGC_STATUS_CONCAT_(fgc_expected_, __COUNTER__), lhs, expr)
#define FGC_ASSIGN_OR_RETURN_IMPL_(tmp, lhs, expr) \
  auto tmp = (expr);                               \
  if (!tmp.ok()) return tmp.status();              \
  lhs = std::move(tmp).value()
#define FGC_STATUS_CONCAT_(a, b) FGC_STATUS_CONCAT_INNER_(a, b)
#define FGC_STATUS_CONCAT_INNER_(a, b) a##b
