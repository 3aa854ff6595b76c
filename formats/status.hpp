#pragma once
// Failures from the outside world (files, user input) are values, not exceptions or sentinels.
// Programmer errors (broken invariants) may still throw or assert.
#include <optional>
#include <string>
#include <utility>
#include <variant>

namespace texgrid {

/// What kind of failure, mapped 1:1 to the CLI's exit codes (design.md).
enum class ErrorCode {
  kUsage = 1,        ///< bad command line
  kBadInput = 2,     ///< bad or missing input file, unreadable/unwritable path
  kStageFailed = 3,  ///< a stage ran but failed (e.g. registration did not converge)
};

struct Error {
  ErrorCode code = ErrorCode::kBadInput;
  std::string message;  ///< names the file and the place: "scan.ply: line 12: ..."
};

inline Error BadInput(std::string message) { return {ErrorCode::kBadInput, std::move(message)}; }
inline Error StageFailed(std::string message) { return {ErrorCode::kStageFailed, std::move(message)}; }

/// Success or an Error. `[[nodiscard]]`: ignoring a failure must be a deliberate act.
class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(Error error) : error_(std::move(error)) {}  // NOLINT(google-explicit-constructor)
  bool ok() const { return !error_.has_value(); }
  explicit operator bool() const { return ok(); }
  const Error& error() const { return *error_; }

 private:
  std::optional<Error> error_;
};

/// A value of type T or an Error.
template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : data_(std::move(value)) {}      // NOLINT(google-explicit-constructor)
  Result(Error error) : data_(std::move(error)) {}  // NOLINT(google-explicit-constructor)
  bool ok() const { return std::holds_alternative<T>(data_); }
  explicit operator bool() const { return ok(); }
  const Error& error() const { return std::get<Error>(data_); }
  Status status() const { return ok() ? Status() : Status(error()); }
  T& value() & { return std::get<T>(data_); }
  const T& value() const& { return std::get<T>(data_); }
  T&& value() && { return std::get<T>(std::move(data_)); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }

 private:
  std::variant<T, Error> data_;
};

}  // namespace texgrid
