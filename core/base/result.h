// Errors as values at the edges: parsing and I/O return Result<T>.
#pragma once

#include <string>
#include <utility>
#include <variant>

namespace camx {

// A user-facing error message; it names the file, key or line and what was expected.
struct Error {
  std::string message;
};

template <class T>
class Result {
 public:
  Result(T value) : v_(std::move(value)) {}
  Result(Error error) : v_(std::move(error)) {}

  bool ok() const { return std::holds_alternative<T>(v_); }
  explicit operator bool() const { return ok(); }
  T& value() { return std::get<T>(v_); }
  const T& value() const { return std::get<T>(v_); }
  T& operator*() { return value(); }
  T* operator->() { return &value(); }
  const Error& error() const { return std::get<Error>(v_); }

 private:
  std::variant<T, Error> v_;
};

// Result for functions that produce nothing but may fail.
struct Ok {};
using Status = Result<Ok>;

}  // namespace camx
