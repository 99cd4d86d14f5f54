#pragma once
// One exception base for the whole engine, split like BehaviorTree.CPP: LogicError for mistakes
// in a model or a state's declaration (fixable before anything runs), RuntimeError for data that
// turns out wrong while a behavior runs. Both carry the state path they concern, when there is one.

#include <stdexcept>
#include <string>

namespace tandem {

class Error : public std::runtime_error {
public:
  Error(std::string path, const std::string& message)
      : std::runtime_error(path.empty() ? message : path + ": " + message), path_(std::move(path)) {}
  explicit Error(const std::string& message) : Error(std::string{}, message) {}

  /// The state path this error concerns ("" when it concerns no single state).
  [[nodiscard]] const std::string& path() const noexcept { return path_; }

private:
  std::string path_;
};

/// A mistake in a model or a declaration: an unknown outcome, a duplicate key, a bad parameter.
class LogicError : public Error {
public:
  using Error::Error;
};

/// Data that is wrong at run time: a key read before it was written, a value of the wrong type.
class RuntimeError : public Error {
public:
  using Error::Error;
};

}  // namespace tandem
