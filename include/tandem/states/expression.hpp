#pragma once
// Lua 5.4 expressions of the generic states (calculation, condition, decision), run in a sandbox.
//
// An expression is compiled once and evaluated many times. Its source is either an expression
// ("x * 2") or a chunk of statements that returns the result ("local y = x * 2; return y + 1").
// Each evaluation sees its variables (userdata values, converted from JSON) in a fresh environment,
// so nothing an evaluation assigns leaks into the next one.
//
// The sandbox has the base functions, string, table, math and utf8, but no io, os, debug,
// package/require, coroutine, load/loadfile/dofile, string.dump, collectgarbage or print; only
// text chunks are accepted. Every evaluation is bounded in Lua instructions and the sandbox in
// memory; pcall cannot catch either limit. Values convert both ways: null <-> nil, booleans,
// numbers (integers stay integers), strings, arrays <-> sequences, objects <-> tables with string
// keys. Tables made from JSON remember whether they were arrays or objects, so an empty array stays
// an array; a table built in Lua is an array when its keys are 1..n, else an object.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "tandem/core/value.hpp"

namespace tandem::states {

namespace detail {
struct LuaSandbox;
}

/// What one sandbox may use.
struct SandboxLimits {
  /// Lua VM instructions one evaluation may run (counted in steps of 1000).
  std::uint64_t instructions = 1'000'000;
  /// Bytes the sandbox may hold at once, its own standard library (~25 KiB) included.
  std::size_t memory = std::size_t{4} * 1024 * 1024;
};

class Expression {
public:
  /// Compiles `source` with the free variables `variables` (Lua names: identifiers that are not Lua
  /// keywords). `where` names the owner (a state's path) in every error. Throws LogicError naming
  /// `where` and quoting the source when it does not compile or a variable name is not a Lua name.
  Expression(std::string where, std::string source, std::vector<std::string> variables, SandboxLimits limits = {});
  Expression(Expression&& other) noexcept;
  Expression& operator=(Expression&& other) noexcept;
  Expression(const Expression&) = delete;
  Expression& operator=(const Expression&) = delete;
  ~Expression();

  /// Runs the expression with one value per variable, in the order of `variables()` (nullptr: nil).
  /// Throws RuntimeError naming `where` and quoting the source when it fails, runs out of
  /// instructions or memory, or returns something userdata cannot hold (a function, a table with
  /// mixed keys, a cycle, inf or NaN, text that is not UTF-8).
  [[nodiscard]] Value evaluate(std::span<const Value* const> values);
  [[nodiscard]] Value evaluate(std::initializer_list<const Value*> values) {
    return evaluate(std::span<const Value* const>(values.begin(), values.size()));
  }

  [[nodiscard]] const std::string& source() const noexcept { return source_; }
  [[nodiscard]] const std::string& where() const noexcept { return where_; }
  [[nodiscard]] const std::vector<std::string>& variables() const noexcept { return variables_; }
  [[nodiscard]] const SandboxLimits& limits() const noexcept { return limits_; }
  /// The source in quotes for messages, shortened when long: 'x * 2'.
  [[nodiscard]] std::string quoted() const { return quote(source_); }
  /// Bytes the sandbox holds now.
  [[nodiscard]] std::size_t memory_in_use() const noexcept;

  /// Why `source` does not compile, or nullopt: for checkers that want to report it early.
  [[nodiscard]] static std::optional<std::string> syntax_error(std::string_view source);
  /// True when `name` can be a Lua variable: an identifier that is not a Lua keyword.
  [[nodiscard]] static bool is_lua_name(std::string_view name) noexcept;
  [[nodiscard]] static std::string quote(std::string_view source);

private:
  std::string where_;
  std::string source_;
  std::vector<std::string> variables_;
  SandboxLimits limits_;
  std::unique_ptr<detail::LuaSandbox> sandbox_;
};

}  // namespace tandem::states
