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

// Thrown by CLI-level helpers and loaders where the only sensible reaction is
// to report and exit non-zero; the message already names file/line/key.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Unwraps an Expected or throws util::Error with its message.
template <typename T>
T ValueOrThrow(Expected<T>&& e) {
  if (!e.ok()) throw Error(e.status().message());
  return std::move(e).value();
}
inline void ThrowIfError(const Status& s) {
  if (!s.ok()) throw Error(s.message());
}

}  // namespace fgc::util

// Precondition check for programmer errors: throws std::logic_error with the
// location so tests can see it and the CLI reports it loudly.
#define FGC_CHECK(cond, msg)                                                          \
  do {                                                                                \
    if (!(cond))                                                                      \
      throw std::logic_error(std::string(__FILE__) + ":" + std::to_string(__LINE__) + \
                             ": check failed: " #cond ": " + std::string(msg));       \
  } while (0)
