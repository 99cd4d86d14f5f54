// The Lua sandbox of the expression states: conversion both ways, escapes refused, limits enforced
// (and not catchable by pcall), and errors that name the owner and quote the expression.
#include <gtest/gtest.h>

#include <chrono>

#include "tandem/core/error.hpp"
#include "tandem/states/expression.hpp"

using namespace tandem;
using tandem::states::Expression;
using tandem::states::SandboxLimits;

namespace {

constexpr SandboxLimits small{.instructions = 200'000, .memory = 1024 * 1024};

Value eval(const std::string& source, const Value& x = nullptr, SandboxLimits limits = small) {
  Expression e("/calc", source, {"x"}, limits);
  return e.evaluate({&x});
}

/// The message of the RuntimeError that evaluating `source` throws ("" when it does not throw).
std::string failure(const std::string& source, const Value& x = nullptr, SandboxLimits limits = small) {
  try {
    (void)eval(source, x, limits);
  } catch (const RuntimeError& e) {
    EXPECT_EQ(e.path(), "/calc");
    return e.what();
  }
  return "";
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace

TEST(Sandbox, IntegersStayIntegersAndDivisionGivesFloats) {
  const Value doubled = eval("x * 2", 21);
  EXPECT_EQ(doubled, 42);
  EXPECT_TRUE(doubled.is_number_integer());
  const Value half = eval("x / 2", 21);
  EXPECT_TRUE(half.is_number_float());
  EXPECT_DOUBLE_EQ(half.get<double>(), 10.5);
}

TEST(Sandbox, StatementsWithReturnAreAccepted) {
  EXPECT_EQ(eval("local y = x + 1\nreturn y * 2", 4), 10);
  EXPECT_EQ(eval("if x > 3 then return 'big' else return 'small' end", 4), "big");
  EXPECT_EQ(eval("local y = 1", 4), nullptr);  // no return: nil, which is null
}

TEST(Sandbox, StringLibraryWorksOnValuesAndAsMethods) {
  EXPECT_EQ(eval("string.upper(x) .. x:len()", "abc"), "ABC3");
  EXPECT_EQ(eval("string.format('%.2f', x)", 3.14159), "3.14");
  EXPECT_EQ(eval("math.max(x[1], x[2])", Value::array({3, 7})), 7);
  EXPECT_EQ(eval("table.concat(x, '-')", Value::array({"a", "b"})), "a-b");
}

TEST(Sandbox, JsonValuesConvertToLuaAndBack) {
  const Value pose = {{"position", {{"x", 1.5}, {"y", -2}}}, {"tags", {"a", "b"}}, {"ok", true}, {"none", nullptr}};
  EXPECT_EQ(eval("x", pose), Value({{"position", {{"x", 1.5}, {"y", -2}}}, {"tags", {"a", "b"}}, {"ok", true}}));
  EXPECT_EQ(eval("x.position.x + x.position.y", pose), -0.5);
  EXPECT_EQ(eval("#x.tags", pose), 2);
  // Empty containers keep their kind; arrays keep their holes.
  EXPECT_EQ(eval("x", Value::array()), Value::array());
  EXPECT_EQ(eval("x", Value::object()), Value::object());
  EXPECT_EQ(eval("x", Value::array({1, nullptr, 3})), Value::array({1, nullptr, 3}));
  // Tables made in Lua: a sequence is an array, anything else an object.
  EXPECT_EQ(eval("{1, 2, 3}"), Value::array({1, 2, 3}));
  EXPECT_EQ(eval("{a = 1, b = {true, false}}"), Value({{"a", 1}, {"b", {true, false}}}));
  EXPECT_EQ(eval("{}"), Value::array());
  EXPECT_EQ(eval("{[1] = 'a', [3] = 'c'}"), Value({{"1", "a"}, {"3", "c"}}));
  EXPECT_EQ(eval("x.n + 1", Value{{"n", 9007199254740993LL}}), 9007199254740994LL);  // 64-bit integers exactly
}

TEST(Sandbox, EveryEvaluationStartsAfresh) {
  Expression e("/calc", "counter = (counter or 0) + 1; return counter", {});
  EXPECT_EQ(e.evaluate({}), 1);
  EXPECT_EQ(e.evaluate({}), 1);
}

TEST(Sandbox, DangerousLibrariesAreAbsent) {
  for (const char* source :
       {"os.execute('touch /tmp/tandem-sandbox-escape')", "io.open('/etc/passwd')", "require('os')",
        "load('return 1')()", "loadfile('/etc/passwd')", "dofile('/etc/passwd')", "loadstring('return 1')",
        "string.dump(function() end)", "collectgarbage('count')", "debug.getinfo(1)",
        "package.loadlib('libc.so.6', 'system')", "print('hello')", "coroutine.wrap(function() end)", "_G.os"}) {
    const std::string why = failure(source);
    EXPECT_TRUE(contains(why, "attempt to")) << source << " -> " << why;
    EXPECT_TRUE(contains(why, "nil value")) << source << " -> " << why;
  }
  EXPECT_EQ(eval("('').dump == nil and getmetatable('').__index.dump == nil and os == nil and io == nil"), true);
}

TEST(Sandbox, BinaryChunksAreRefused) {
  try {
    Expression e("/calc", std::string("\x1bLua\x54\x00", 6), {});
    FAIL() << "a binary chunk compiled";
  } catch (const LogicError& e) {
    EXPECT_TRUE(contains(e.what(), "binary")) << e.what();
  }
}

TEST(Sandbox, EndlessLoopIsStopped) {
  const auto start = std::chrono::steady_clock::now();
  const std::string why = failure("while true do end");
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
  EXPECT_TRUE(contains(why, "/calc: expression 'while true do end' ran longer than 200000 Lua instructions")) << why;
}

TEST(Sandbox, PcallCannotCatchTheInstructionLimit) {
  const std::string why = failure("while true do pcall(function() while true do end end) end");
  EXPECT_TRUE(contains(why, "ran longer than")) << why;
  EXPECT_TRUE(contains(failure("for i = 1, 10 do xpcall(function() while true do end end, function(m) return m end) "
                               "end return 'escaped'"),
                       "ran longer than"));
}

TEST(Sandbox, HugeAllocationIsStopped) {
  const std::string why = failure("string.rep('x', 1 << 30)");
  EXPECT_TRUE(contains(why, "/calc: expression 'string.rep('x', 1 << 30)' needs more than 1 MiB of memory")) << why;
  // A table growing without end, with instructions to spare: the memory limit stops it.
  const std::string table = failure("local t = {} for i = 1, 1e8 do t[i] = i end return #t", nullptr,
                                    {.instructions = 1'000'000'000, .memory = 1024 * 1024});
  EXPECT_TRUE(contains(table, "needs more than 1 MiB")) << table;
}

TEST(Sandbox, PcallCannotCatchTheMemoryLimit) {
  const std::string why = failure("local ok = pcall(string.rep, 'x', 1 << 30) return ok");
  EXPECT_TRUE(contains(why, "needs more than")) << why;
}

TEST(Sandbox, SandboxRecoversAfterALimit) {
  Expression e("/calc", "x == 0 and #string.rep('x', 1 << 30) or x + 1", {"x"}, small);
  const Value zero = 0, one = 1;
  EXPECT_THROW((void)e.evaluate({&zero}), RuntimeError);
  EXPECT_EQ(e.evaluate({&one}), 2);
  EXPECT_LT(e.memory_in_use(), small.memory);
  EXPECT_GT(e.memory_in_use(), 0u);

  Expression loop("/calc", "x == 0 and (function() while true do end end)() or x + 1", {"x"}, small);
  EXPECT_THROW((void)loop.evaluate({&zero}), RuntimeError);
  EXPECT_EQ(loop.evaluate({&one}), 2);
}

TEST(Sandbox, RepeatingAnEmptyStringCostsNothing) {
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(eval("string.rep('', 1e15)"), "");
  EXPECT_EQ(eval("('ab'):rep(3, ',')"), "ab,ab,ab");
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(2));
}

TEST(Sandbox, SyntaxErrorNamesOwnerAndQuotesTheExpression) {
  try {
    Expression e("/plan/calc", "x +", {"x"});
    FAIL() << "compiled";
  } catch (const LogicError& e) {
    EXPECT_EQ(e.path(), "/plan/calc");
    EXPECT_TRUE(contains(e.what(), "/plan/calc: expression 'x +' does not compile: expression:1:")) << e.what();
  }
  // Statements are reported as statements.
  const auto why = Expression::syntax_error("local y = \nreturn y +");
  ASSERT_TRUE(why);
  EXPECT_TRUE(contains(*why, "expression:2:")) << *why;
  EXPECT_FALSE(Expression::syntax_error("x * 2"));
}

TEST(Sandbox, RuntimeErrorNamesOwnerAndQuotesTheExpression) {
  const std::string why = failure("x.missing.field", Value::object());
  EXPECT_TRUE(contains(why, "/calc: expression 'x.missing.field' failed: expression:1: attempt to index a nil value"))
      << why;
  EXPECT_TRUE(contains(failure("error('no route')"), "failed: expression:1: no route"));
  EXPECT_TRUE(contains(failure("error({})"), "failed: error with a table value"));
}

TEST(Sandbox, ResultsUserdataCannotHoldAreErrors) {
  EXPECT_TRUE(contains(failure("function() end"), "returned a function, which userdata cannot hold"));
  EXPECT_TRUE(contains(failure("{pos = {1, string.len}}"),
                       "returned a function, which userdata cannot hold (at "
                       "result.pos[2])"));
  EXPECT_TRUE(contains(failure("1 / 0"), "returned an infinite number"));
  EXPECT_TRUE(contains(failure("0 / 0"), "returned NaN"));
  EXPECT_TRUE(contains(failure("local t = {} t.self = t return t"), "nested deeper than"));
  EXPECT_TRUE(contains(failure("'\\xff\\xfe'"), "not valid UTF-8"));
  EXPECT_TRUE(contains(failure("{[true] = 1}"), "a key of type boolean"));
  EXPECT_EQ(eval("'h\\u{e9}'"), "h\xc3\xa9");
}

TEST(Sandbox, VariablesMustBeLuaNames) {
  EXPECT_THROW(Expression("/calc", "1", {"end"}), LogicError);
  EXPECT_THROW(Expression("/calc", "1", {"2x"}), LogicError);
  EXPECT_TRUE(Expression::is_lua_name("distance_2"));
  EXPECT_FALSE(Expression::is_lua_name("while"));
}

TEST(Sandbox, LongExpressionsAreShortenedInMessages) {
  const std::string quoted = Expression::quote(std::string(500, 'a'));
  EXPECT_LT(quoted.size(), 170u);
  EXPECT_EQ(quoted.substr(quoted.size() - 4), "...'");
  EXPECT_EQ(Expression::quote("a +\n   b"), "'a + b'");
  EXPECT_EQ(Expression::quote(std::string("a\0b", 3)), "'a\\x00b'");
}
