// Result<T>: a value or an Error, for operations on untrusted input (files,
// proofs, peer messages) where failure is ordinary and must be reported,
// never thrown across the core's boundary.
//
// An Error is a one-line message for people and a code for programs: the
// code says what kind of failure it was, so that a caller can act on the
// difference (a state file that is corrupt is rebuilt; one that could not be
// read is left alone) without parsing the message. Error{"..."} without a
// code is kUnspecified: a failure no caller needs to tell from others.
//
// Composition, as Abseil's status macros: the first failure goes up as it
// is, code and all (Error{r.error()} would keep only the message):
//   SWARMPROOF_RETURN_IF_ERROR(store.Save(state));
//   SWARMPROOF_ASSIGN_OR_RETURN(auto tree, LoadTree(path));
//   return loaded.failure().Wrapped(path + ": ");  // with context, same code
//
// Invariant: exactly one of value() and error() is meaningful; ok() tells which.
#ifndef SWARMPROOF_UTIL_RESULT_H_
#define SWARMPROOF_UTIL_RESULT_H_

#include <string>
#include <string_view>
#include <utility>
#include <variant>

namespace swarmproof {

enum class ErrorCode {
  kUnspecified,
  kInvalidArgument,  // the input is not what the operation accepts (a mission file's JSON, an option)
  kCorruption,       // stored bytes fail their checks (magic, checksum, lengths): truncated, torn or altered
  kIoError,          // the operating system failed a file operation; the file itself may be fine
  kNotFound,         // the file (or other named thing) does not exist
  kMismatch,         // well formed, but does not match what it must (a proof and a root, a signature and a key)
};

// "corruption", "I/O error", ...: for logs and tests.
inline std::string_view ErrorCodeName(ErrorCode code);

struct Error {
  std::string message;
  ErrorCode code = ErrorCode::kUnspecified;

  static Error InvalidArgument(std::string m) { return {std::move(m), ErrorCode::kInvalidArgument}; }
  static Error Corruption(std::string m) { return {std::move(m), ErrorCode::kCorruption}; }
  static Error IoError(std::string m) { return {std::move(m), ErrorCode::kIoError}; }
  static Error NotFound(std::string m) { return {std::move(m), ErrorCode::kNotFound}; }
  static Error Mismatch(std::string m) { return {std::move(m), ErrorCode::kMismatch}; }

  // The same failure told with more context around it: the code is kept,
  // so that wrapping a message on its way up does not lose what it was.
  Error Wrapped(std::string_view before, std::string_view after = {}) const {
    return {std::string(before) + message + std::string(after), code};
  }
};

template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::move(value)) {}  // NOLINT: implicit by design
  Result(Error error) : v_(std::move(error)) {}  // NOLINT

  bool ok() const { return std::holds_alternative<T>(v_); }
  explicit operator bool() const { return ok(); }

  // REQUIRES: ok()
  const T& value() const& { return std::get<T>(v_); }
  T& value() & { return std::get<T>(v_); }
  T&& value() && { return std::get<T>(std::move(v_)); }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }

  // REQUIRES: !ok()
  const std::string& error() const { return failure().message; }
  ErrorCode code() const { return failure().code; }
  const Error& failure() const { return std::get<Error>(v_); }
  bool Is(ErrorCode c) const { return !ok() && code() == c; }

 private:
  std::variant<T, Error> v_;
};

// For operations that return nothing but may fail.
struct Ok {};
using Status = Result<Ok>;
inline Status OkStatus() { return Ok{}; }

inline std::string_view ErrorCodeName(ErrorCode code) {
  switch (code) {
    case ErrorCode::kUnspecified: return "error";
    case ErrorCode::kInvalidArgument: return "invalid argument";
    case ErrorCode::kCorruption: return "corruption";
    case ErrorCode::kIoError: return "I/O error";
    case ErrorCode::kNotFound: return "not found";
    case ErrorCode::kMismatch: return "mismatch";
  }
  return "error";
}

}  // namespace swarmproof

// Returns the failure of `expr` (a Status or any Result) from the enclosing
// function, whose Result type takes an Error.
#define SWARMPROOF_RETURN_IF_ERROR(expr)                             \
  do {                                                               \
    if (auto swarmproof_result_ = (expr); !swarmproof_result_.ok()) { \
      return swarmproof_result_.failure();                           \
    }                                                                \
  } while (false)

// `lhs = value of expr`, or returns its failure. `lhs` may declare
// (`auto x`, `const Tree& t` is not allowed: it would bind to a temporary).
#define SWARMPROOF_ASSIGN_OR_RETURN(lhs, expr) \
  SWARMPROOF_ASSIGN_OR_RETURN_IMPL_(SWARMPROOF_RESULT_CONCAT_(swarmproof_result_, __LINE__), lhs, expr)
#define SWARMPROOF_ASSIGN_OR_RETURN_IMPL_(tmp, lhs, expr) \
  auto tmp = (expr);                                      \
  if (!tmp.ok()) return tmp.failure();                    \
  lhs = std::move(tmp).value()
#define SWARMPROOF_RESULT_CONCAT_(a, b) SWARMPROOF_RESULT_CONCAT_INNER_(a, b)
#define SWARMPROOF_RESULT_CONCAT_INNER_(a, b) a##b

#endif  // SWARMPROOF_UTIL_RESULT_H_
