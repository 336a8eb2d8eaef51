// Result<T>: a value or a one-line error message, for operations on untrusted
// input (files, proofs, peer messages) where failure is ordinary and must be
// reported, never thrown across the core's boundary.
//
// Invariant: exactly one of value() and error() is meaningful; ok() tells which.
#ifndef SWARMPROOF_UTIL_RESULT_H_
#define SWARMPROOF_UTIL_RESULT_H_

#include <string>
#include <utility>
#include <variant>

namespace swarmproof {

struct Error {
  std::string message;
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
  const std::string& error() const { return std::get<Error>(v_).message; }

 private:
  std::variant<T, Error> v_;
};

// For operations that return nothing but may fail.
struct Ok {};
using Status = Result<Ok>;
inline Status OkStatus() { return Ok{}; }

}  // namespace swarmproof

#endif  // SWARMPROOF_UTIL_RESULT_H_
