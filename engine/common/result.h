#pragma once

#include <cassert>
#include <optional>
#include <string>
#include <utility>

namespace lidarmap {

// A value or an error message a user can act on. Used at the edges (network, files, input).
template <typename T>
class Result {
 public:
  Result(T value) : value_(std::move(value)) {}  // NOLINT: implicit on purpose
  static Result failure(std::string message) {
    Result r;
    r.error_ = std::move(message);
    return r;
  }
  bool ok() const { return value_.has_value(); }
  explicit operator bool() const { return ok(); }
  // Only on success (checked in debug builds).
  const T& value() const& {
    assert(value_);
    return *value_;
  }
  T& value() & {
    assert(value_);
    return *value_;
  }
  T&& value() && {
    assert(value_);
    return std::move(*value_);
  }
  const T& operator*() const { return *value_; }
  T& operator*() { return *value_; }
  const T* operator->() const { return &*value_; }
  T* operator->() { return &*value_; }
  const std::string& error() const { return error_; }

 private:
  Result() = default;
  std::optional<T> value_;
  std::string error_;
};

// Result<void>: success or an error message.
struct Status {
  static Status success() { return Status(); }
  static Status failure(std::string message) {
    Status s;
    s.ok_ = false;
    s.error_ = std::move(message);
    return s;
  }
  bool ok() const { return ok_; }
  explicit operator bool() const { return ok_; }
  const std::string& error() const { return error_; }

 private:
  bool ok_ = true;
  std::string error_;
};

}  // namespace lidarmap
