// Expected failures as values.
//
// A planner run can fail for reasons a user must act on: a scenario file that does not parse,
// a start that is not posable, a budget that ran out. Those are not exceptional; they are
// returned as an `Error` inside a `Result<T>` (a minimal std::expected, which needs C++23).
// Exceptions are used only at the program's edge (the command-line app).
#pragma once

#include <string>
#include <utility>
#include <variant>

namespace corridor {

enum class ErrorCode {
  kInvalidInput,    // a file or option that does not meet its contract
  kIo,              // a file that cannot be opened, read or written
  kNotPosable,      // start or goal cannot hold the vehicle with its uncertainty
  kNoPath,          // the search space is exhausted without reaching the goal
  kBudgetExceeded,  // a time, expansion or memory budget ran out
  kInternal,        // a broken invariant: a bug, never the user's fault
};

struct Error {
  ErrorCode code = ErrorCode::kInternal;
  std::string message;
};

inline Error make_error(ErrorCode code, std::string message) { return {code, std::move(message)}; }

template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : storage_(std::move(value)) {}          // NOLINT(google-explicit-constructor)
  Result(Error error) : storage_(std::move(error)) {}      // NOLINT(google-explicit-constructor)

  bool ok() const { return std::holds_alternative<T>(storage_); }
  explicit operator bool() const { return ok(); }

  const T& value() const& { return std::get<T>(storage_); }
  T& value() & { return std::get<T>(storage_); }
  T&& value() && { return std::get<T>(std::move(storage_)); }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }

  const Error& error() const { return std::get<Error>(storage_); }

 private:
  std::variant<T, Error> storage_;
};

// Result<void>: success carries nothing.
struct Ok {};
using Status = Result<Ok>;

}  // namespace corridor
