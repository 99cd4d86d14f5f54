#include "tandem/states/expression.hpp"

#include <lua.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "tandem/core/error.hpp"
#include "tandem/core/spec.hpp"

// How the sandbox stays safe:
// - Lua raises errors with longjmp, which must not cross C++ frames that own resources. Every Lua
//   call that may raise (anything that allocates) runs inside lua_pcall, in a body whose locals are
//   trivially destructible; C++ exceptions are thrown only after lua_pcall has returned.
// - Results are converted to JSON outside protected mode, with API calls that never raise.
// - The instruction limit is a count hook; the memory limit is the allocator. pcall and xpcall are
//   replaced so that neither limit can be caught and ignored by the expression.

namespace tandem::states {

namespace {

constexpr int hook_interval = 1000;  // instructions between two checks of the limit
constexpr int max_depth = 64;        // nesting of converted values

// Addresses used as registry keys.
char chunk_key;
char env_meta_key;
char array_meta_key;
char object_meta_key;

constexpr std::array<std::string_view, 22> lua_keywords{
    "and", "break", "do",  "else", "elseif", "end",    "false",  "for",  "function", "goto",  "if",
    "in",  "local", "nil", "not",  "or",     "repeat", "return", "then", "true",     "until", "while"};

std::string mebibytes(std::size_t bytes) {
  std::array<char, 32> text{};
  std::snprintf(text.data(), text.size(), "%.3g MiB", static_cast<double>(bytes) / (1024.0 * 1024.0));
  return text.data();
}

bool valid_utf8(std::string_view s) noexcept {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t n = 0;
    std::uint32_t cp = 0;
    if (c < 0x80) {
      ++i;
      continue;
    }
    if ((c & 0xE0) == 0xC0) {
      n = 1;
      cp = c & 0x1F;
    } else if ((c & 0xF0) == 0xE0) {
      n = 2;
      cp = c & 0x0F;
    } else if ((c & 0xF8) == 0xF0) {
      n = 3;
      cp = c & 0x07;
    } else {
      return false;
    }
    if (i + n >= s.size()) return false;
    for (std::size_t k = 1; k <= n; ++k) {
      const auto cc = static_cast<unsigned char>(s[i + k]);
      if ((cc & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (cc & 0x3F);
    }
    const std::uint32_t min_for_length[] = {0, 0x80, 0x800, 0x10000};
    if (cp < min_for_length[n] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += n + 1;
  }
  return true;
}

/// Runs `body(L)` in protected mode. `body` must not throw, and what it keeps on the C++ stack must
/// be trivially destructible: a Lua error unwinds it with longjmp.
template <typename Body>
int trampoline(lua_State* L) {
  Body& body = *static_cast<Body*>(lua_touserdata(L, 1));
  lua_remove(L, 1);
  return body(L);
}

template <typename Body>
int run_protected(lua_State* L, Body& body, int results) {
  lua_pushcfunction(L, &trampoline<Body>);
  lua_pushlightuserdata(L, &body);
  return lua_pcall(L, 1, results, 0);
}

/// A result that userdata cannot hold, with where in the result it sits.
struct ConversionError {
  std::string what;
  std::string where;  ///< "[2].pose" or "" for the result itself
};

}  // namespace

namespace detail {

struct LuaSandbox {
  explicit LuaSandbox(const SandboxLimits& limits);
  LuaSandbox(const LuaSandbox&) = delete;
  LuaSandbox& operator=(const LuaSandbox&) = delete;
  ~LuaSandbox() {
    if (L) {
      instructions = 0;  // finalizers that run now get one evaluation's budget
      lua_close(L);
    }
  }

  [[nodiscard]] static LuaSandbox& of(lua_State* L) noexcept {
    void* ud = nullptr;
    lua_getallocf(L, &ud);
    return *static_cast<LuaSandbox*>(ud);
  }

  lua_State* L = nullptr;
  std::size_t used = 0;
  std::size_t memory_limit = 0;
  std::uint64_t instructions = 0;
  std::uint64_t instruction_limit = 0;
  bool timed_out = false;     ///< the instruction limit was reached in this evaluation
  bool memory_error = false;  ///< a memory error was re-raised past a pcall in this evaluation
};

}  // namespace detail

namespace {

// The Lua allocator interface is malloc-style by definition.
// NOLINTBEGIN(cppcoreguidelines-no-malloc,cppcoreguidelines-owning-memory)
void* sandbox_alloc(void* ud, void* ptr, std::size_t osize, std::size_t nsize) noexcept {
  auto& s = *static_cast<detail::LuaSandbox*>(ud);
  const std::size_t old = ptr ? osize : 0;  // without ptr, osize says what kind of object is made
  if (nsize == 0) {
    std::free(ptr);
    s.used -= old;
    return nullptr;
  }
  const std::size_t others = s.used - old;
  if (nsize > old && (others > s.memory_limit || nsize > s.memory_limit - others)) return nullptr;
  void* p = std::realloc(ptr, nsize);
  if (!p) return nullptr;
  s.used = others + nsize;
  return p;
}
// NOLINTEND(cppcoreguidelines-no-malloc,cppcoreguidelines-owning-memory)

void count_hook(lua_State* L, lua_Debug* /*ar*/) {
  auto& s = detail::LuaSandbox::of(L);
  s.instructions += hook_interval;
  if (s.instructions > s.instruction_limit) {
    s.timed_out = true;
    luaL_error(L, "instruction limit reached");
  }
}

int panic(lua_State* L) {
  const char* message = lua_type(L, -1) == LUA_TSTRING ? lua_tostring(L, -1) : "(no message)";
  std::fprintf(stderr, "tandem: unprotected error in a Lua sandbox: %s\n", message);
  return 0;  // Lua aborts
}

/// After an error inside pcall/xpcall: re-raises it when it is a limit, so that it cannot be caught.
bool reraise_limit(lua_State* L, int status) {
  auto& s = detail::LuaSandbox::of(L);
  if (status == LUA_ERRMEM) s.memory_error = true;
  return s.timed_out || s.memory_error;
}

int finish_pcall(lua_State* L, int status, int extra) {
  if (status != LUA_OK) {
    if (reraise_limit(L, status)) return lua_error(L);
    lua_pushboolean(L, 0);
    lua_pushvalue(L, -2);
    return 2;
  }
  return lua_gettop(L) - extra;
}

int safe_pcall(lua_State* L) {
  luaL_checkany(L, 1);
  lua_pushboolean(L, 1);
  lua_insert(L, 1);
  return finish_pcall(L, lua_pcall(L, lua_gettop(L) - 2, LUA_MULTRET, 0), 0);
}

int safe_xpcall(lua_State* L) {
  const int n = lua_gettop(L);
  luaL_checktype(L, 2, LUA_TFUNCTION);
  lua_pushboolean(L, 1);
  lua_pushvalue(L, 1);
  lua_rotate(L, 3, 2);
  return finish_pcall(L, lua_pcall(L, n - 2, LUA_MULTRET, 2), 2);
}

/// string.rep, except that repeating an empty string costs nothing: the original loops n times.
int safe_rep(lua_State* L) {
  std::size_t length = 0, separator = 0;
  luaL_checklstring(L, 1, &length);
  const lua_Integer n = luaL_checkinteger(L, 2);
  luaL_optlstring(L, 3, "", &separator);
  if (n > 0 && length + separator == 0) {
    lua_pushliteral(L, "");
    return 1;
  }
  lua_pushvalue(L, lua_upvalueindex(1));
  lua_insert(L, 1);
  lua_call(L, lua_gettop(L) - 1, 1);
  return 1;
}

int setup(lua_State* L) {
  const std::array<std::pair<const char*, lua_CFunction>, 5> libraries{{{LUA_GNAME, luaopen_base},
                                                                        {LUA_TABLIBNAME, luaopen_table},
                                                                        {LUA_STRLIBNAME, luaopen_string},
                                                                        {LUA_MATHLIBNAME, luaopen_math},
                                                                        {LUA_UTF8LIBNAME, luaopen_utf8}}};
  for (const auto& [name, open] : libraries) {
    luaL_requiref(L, name, open, 1);
    lua_pop(L, 1);
  }
  for (const char* name : {"dofile", "loadfile", "load", "loadstring", "collectgarbage", "print", "warn", "require",
                           "module", LUA_GNAME}) {
    lua_pushnil(L);
    lua_setglobal(L, name);
  }
  lua_pushcfunction(L, safe_pcall);
  lua_setglobal(L, "pcall");
  lua_pushcfunction(L, safe_xpcall);
  lua_setglobal(L, "xpcall");

  lua_getglobal(L, LUA_STRLIBNAME);  // also the strings' __index: ("").dump must be gone too
  lua_pushnil(L);
  lua_setfield(L, -2, "dump");
  lua_getfield(L, -1, "rep");
  lua_pushcclosure(L, safe_rep, 1);
  lua_setfield(L, -2, "rep");
  lua_pop(L, 1);

  // Each evaluation's environment: its variables, then the globals; its metatable is hidden.
  lua_createtable(L, 0, 2);
  lua_pushglobaltable(L);
  lua_setfield(L, -2, "__index");
  lua_pushboolean(L, 0);
  lua_setfield(L, -2, "__metatable");
  lua_rawsetp(L, LUA_REGISTRYINDEX, &env_meta_key);

  // Markers of tables made from JSON arrays and objects.
  lua_createtable(L, 0, 1);
  lua_pushliteral(L, "array");
  lua_setfield(L, -2, "__name");
  lua_rawsetp(L, LUA_REGISTRYINDEX, &array_meta_key);
  lua_createtable(L, 0, 1);
  lua_pushliteral(L, "object");
  lua_setfield(L, -2, "__name");
  lua_rawsetp(L, LUA_REGISTRYINDEX, &object_meta_key);
  return 0;
}

/// Pushes `v` as a Lua value (protected mode only: may raise).
void push_json(lua_State* L, const Value& v, int depth) {
  if (depth > max_depth) luaL_error(L, "a userdata value is nested deeper than %d levels", max_depth);
  luaL_checkstack(L, 4, "a userdata value is nested too deep");
  switch (v.type()) {
    case Value::value_t::null:
    case Value::value_t::discarded: lua_pushnil(L); return;
    case Value::value_t::boolean: lua_pushboolean(L, *v.get_ptr<const bool*>() ? 1 : 0); return;
    case Value::value_t::number_integer: lua_pushinteger(L, *v.get_ptr<const std::int64_t*>()); return;
    case Value::value_t::number_unsigned: {
      const std::uint64_t u = *v.get_ptr<const std::uint64_t*>();
      if (u <= static_cast<std::uint64_t>(std::numeric_limits<lua_Integer>::max())) {
        lua_pushinteger(L, static_cast<lua_Integer>(u));
      } else {
        lua_pushnumber(L, static_cast<lua_Number>(u));
      }
      return;
    }
    case Value::value_t::number_float: lua_pushnumber(L, *v.get_ptr<const double*>()); return;
    case Value::value_t::string: {
      const std::string& s = *v.get_ptr<const std::string*>();
      lua_pushlstring(L, s.data(), s.size());
      return;
    }
    case Value::value_t::array: {
      const auto& items = *v.get_ptr<const Value::array_t*>();
      lua_createtable(L, static_cast<int>(std::min<std::size_t>(items.size(), 1u << 20)), 0);
      lua_Integer i = 1;
      for (auto it = items.begin(); it != items.end(); ++it, ++i) {
        push_json(L, *it, depth + 1);
        lua_rawseti(L, -2, i);
      }
      lua_rawgetp(L, LUA_REGISTRYINDEX, &array_meta_key);
      lua_setmetatable(L, -2);
      return;
    }
    case Value::value_t::object: {
      const auto& fields = *v.get_ptr<const Value::object_t*>();
      lua_createtable(L, 0, static_cast<int>(std::min<std::size_t>(fields.size(), 1u << 20)));
      for (auto it = fields.begin(); it != fields.end(); ++it) {
        lua_pushlstring(L, it->first.data(), it->first.size());
        push_json(L, it->second, depth + 1);
        lua_rawset(L, -3);
      }
      lua_rawgetp(L, LUA_REGISTRYINDEX, &object_meta_key);
      lua_setmetatable(L, -2);
      return;
    }
    case Value::value_t::binary: luaL_error(L, "binary userdata values cannot be used in expressions"); return;
  }
}

bool has_metatable(lua_State* L, int index, const void* key) noexcept {
  if (!lua_getmetatable(L, index)) return false;
  lua_rawgetp(L, LUA_REGISTRYINDEX, key);
  const bool same = lua_rawequal(L, -1, -2) != 0;
  lua_pop(L, 2);
  return same;
}

Value to_json(lua_State* L, int index, int depth);

Value table_to_json(lua_State* L, int index, int depth) {
  if (depth > max_depth) {
    throw ConversionError{
        "a table nested deeper than " + std::to_string(max_depth) + " levels (does it contain itself?)", {}};
  }
  if (!lua_checkstack(L, 4)) throw ConversionError{"a table nested too deep", {}};
  const bool marked_array = has_metatable(L, index, &array_meta_key);
  const bool marked_object = !marked_array && has_metatable(L, index, &object_meta_key);

  std::size_t count = 0;
  lua_Integer largest = 0;
  bool positive_integer_keys = true;
  lua_pushnil(L);
  while (lua_next(L, index) != 0) {
    ++count;
    if (lua_type(L, -2) == LUA_TNUMBER && lua_isinteger(L, -2) && lua_tointeger(L, -2) >= 1) {
      largest = std::max(largest, lua_tointeger(L, -2));
    } else {
      positive_integer_keys = false;
    }
    lua_pop(L, 1);
  }
  const auto length = static_cast<std::size_t>(largest);
  // A JSON array keeps its holes (nulls); a table built in Lua must be a sequence 1..n.
  const bool as_array =
      !marked_object && positive_integer_keys && (length == count || (marked_array && length <= 2 * count + 16));
  if (as_array) {
    Value out = Value::array();
    for (std::size_t i = 1; i <= length; ++i) {
      lua_rawgeti(L, index, static_cast<lua_Integer>(i));
      try {
        out.push_back(to_json(L, -1, depth + 1));
      } catch (ConversionError& e) {
        e.where = "[" + std::to_string(i) + "]" + e.where;
        throw;
      }
      lua_pop(L, 1);
    }
    return out;
  }
  Value out = Value::object();
  lua_pushnil(L);
  while (lua_next(L, index) != 0) {
    std::string key;
    if (lua_type(L, -2) == LUA_TSTRING) {
      std::size_t n = 0;
      const char* s = lua_tolstring(L, -2, &n);  // a string already: no conversion, which would upset lua_next
      key.assign(s, n);
      if (!valid_utf8(key)) throw ConversionError{"a table key that is not UTF-8 text", {}};
    } else if (lua_type(L, -2) == LUA_TNUMBER && lua_isinteger(L, -2)) {
      key = std::to_string(lua_tointeger(L, -2));
    } else {
      throw ConversionError{std::string("a table with a key of type ") + lua_typename(L, lua_type(L, -2)) +
                                " (JSON objects have text keys)",
                            {}};
    }
    try {
      out[key] = to_json(L, -1, depth + 1);
    } catch (ConversionError& e) {
      e.where = "." + key + e.where;
      throw;
    }
    lua_pop(L, 1);
  }
  return out;
}

/// The Lua value at `index` as JSON. Uses only API calls that never raise a Lua error.
Value to_json(lua_State* L, int index, int depth) {
  index = lua_absindex(L, index);
  switch (lua_type(L, index)) {
    case LUA_TNIL: return nullptr;
    case LUA_TBOOLEAN: return lua_toboolean(L, index) != 0;
    case LUA_TNUMBER: {
      if (lua_isinteger(L, index)) return static_cast<std::int64_t>(lua_tointeger(L, index));
      const double d = lua_tonumber(L, index);
      if (!std::isfinite(d)) {
        throw ConversionError{std::string(std::isnan(d) ? "NaN" : "an infinite number") +
                                  ", which JSON cannot hold (a division by zero?)",
                              {}};
      }
      return d;
    }
    case LUA_TSTRING: {
      std::size_t n = 0;
      const char* s = lua_tolstring(L, index, &n);
      std::string text(s, n);
      if (!valid_utf8(text)) throw ConversionError{"text that is not valid UTF-8", {}};
      return text;
    }
    case LUA_TTABLE: return table_to_json(L, index, depth);
    default: {
      const char* type = lua_typename(L, lua_type(L, index));
      throw ConversionError{std::string("a ") + type + ", which userdata cannot hold", {}};
    }
  }
}

bool looks_like_statements(std::string_view source) {
  if (source.starts_with(LUA_SIGNATURE)) return true;  // a binary chunk: the chunk form says it is refused
  if (source.find_first_of(";\n") != std::string_view::npos) return true;
  for (std::string_view word : {"return", "local", "if", "for", "while", "repeat", "do", "goto", "break"}) {
    for (std::size_t at = source.find(word); at != std::string_view::npos; at = source.find(word, at + 1)) {
      const auto part = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
      const bool starts = at == 0 || !part(source[at - 1]);
      const bool ends = at + word.size() == source.size() || !part(source[at + word.size()]);
      if (starts && ends) return true;
    }
  }
  return false;
}

}  // namespace

detail::LuaSandbox::LuaSandbox(const SandboxLimits& limits)
    : memory_limit(limits.memory), instruction_limit(limits.instructions) {
  L = lua_newstate(sandbox_alloc, this);
  if (!L) throw LogicError("cannot create a Lua sandbox within " + mebibytes(memory_limit) + " of memory");
  lua_atpanic(L, panic);
  auto body = [](lua_State* S) -> int { return setup(S); };
  if (run_protected(L, body, 0) != LUA_OK) {
    const std::string why = lua_type(L, -1) == LUA_TSTRING ? lua_tostring(L, -1) : "unknown error";
    throw LogicError("cannot set up a Lua sandbox within " + mebibytes(memory_limit) + " of memory: " + why);
  }
  lua_sethook(L, count_hook, LUA_MASKCOUNT, hook_interval);
}

namespace {

/// Compiles `source` into the sandbox's chunk slot; the error message when it does not compile.
std::optional<std::string> compile(lua_State* L, const std::string& source) {
  const std::string as_expression = "return " + source;
  bool compiled = false;
  auto body = [&](lua_State* S) -> int {
    if (luaL_loadbufferx(S, as_expression.data(), as_expression.size(), "=expression", "t") != LUA_OK) {
      if (luaL_loadbufferx(S, source.data(), source.size(), "=expression", "t") != LUA_OK) return 2;
      lua_remove(S, -2);
    }
    lua_rawsetp(S, LUA_REGISTRYINDEX, &chunk_key);
    compiled = true;
    return 0;
  };
  const int status = run_protected(L, body, LUA_MULTRET);
  std::optional<std::string> error;
  if (status != LUA_OK) {
    error = "the Lua sandbox ran out of memory while compiling";
  } else if (!compiled) {
    // Two messages: as an expression (-2) and as statements (-1); report the form it was meant in.
    const int which = looks_like_statements(source) ? -1 : -2;
    error = lua_type(L, which) == LUA_TSTRING ? lua_tostring(L, which) : "it does not compile";
  }
  lua_settop(L, 0);
  return error;
}

}  // namespace

Expression::Expression(std::string where, std::string source, std::vector<std::string> variables, SandboxLimits limits)
    : where_(std::move(where)), source_(std::move(source)), variables_(std::move(variables)), limits_(limits) {
  for (const auto& v : variables_) {
    if (!is_lua_name(v)) {
      throw LogicError(where_, "expression " + quoted() + " cannot have a variable called '" + v +
                                   "': use letters, digits and '_', not a Lua keyword");
    }
  }
  try {
    sandbox_ = std::make_unique<detail::LuaSandbox>(limits_);
  } catch (const LogicError& e) {
    throw LogicError(where_, "expression " + quoted() + ": " + e.what());
  }
  if (auto error = compile(sandbox_->L, source_)) {
    throw LogicError(where_, "expression " + quoted() + " does not compile: " + *error);
  }
}

Expression::Expression(Expression&& other) noexcept = default;
Expression& Expression::operator=(Expression&& other) noexcept = default;
Expression::~Expression() = default;

std::size_t Expression::memory_in_use() const noexcept {
  return sandbox_ ? sandbox_->used : 0;
}

Value Expression::evaluate(std::span<const Value* const> values) {
  if (!sandbox_) throw LogicError(where_, "expression " + quoted() + " was moved from");
  if (values.size() != variables_.size()) {
    throw LogicError(where_, "expression " + quoted() + " has " + std::to_string(variables_.size()) +
                                 " variable(s) but was given " + std::to_string(values.size()) + " value(s)");
  }
  detail::LuaSandbox& s = *sandbox_;
  lua_State* L = s.L;
  lua_settop(L, 0);
  s.instructions = 0;
  s.timed_out = false;
  s.memory_error = false;
  struct ClearStack {
    explicit ClearStack(lua_State* state) noexcept : L(state) {}
    lua_State* L;
    ClearStack(const ClearStack&) = delete;
    ClearStack& operator=(const ClearStack&) = delete;
    ~ClearStack() { lua_settop(L, 0); }
  } clear(L);

  const std::vector<std::string>& names = variables_;
  auto body = [&values, &names](lua_State* S) -> int {
    lua_createtable(S, 0, static_cast<int>(names.size()));
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (!values[i]) continue;
      push_json(S, *values[i], 0);
      lua_setfield(S, -2, names[i].c_str());
    }
    lua_rawgetp(S, LUA_REGISTRYINDEX, &env_meta_key);
    lua_setmetatable(S, -2);
    lua_rawgetp(S, LUA_REGISTRYINDEX, &chunk_key);
    lua_insert(S, -2);
    lua_setupvalue(S, -2, 1);  // the chunk's _ENV
    lua_call(S, 0, 1);
    return 1;
  };
  const int status = run_protected(L, body, 1);
  if (status != LUA_OK) {
    if (s.timed_out) {
      throw RuntimeError(where_, "expression " + quoted() + " ran longer than " + std::to_string(s.instruction_limit) +
                                     " Lua instructions and was stopped: is there an endless loop?");
    }
    if (status == LUA_ERRMEM || s.memory_error) {
      lua_settop(L, 0);
      lua_gc(L, LUA_GCCOLLECT);
      throw RuntimeError(where_, "expression " + quoted() + " needs more than " + mebibytes(s.memory_limit) +
                                     " of memory and was stopped");
    }
    std::string why;
    if (lua_type(L, -1) == LUA_TSTRING) {
      why = lua_tostring(L, -1);
    } else if (lua_type(L, -1) == LUA_TNUMBER) {
      why = "error(" + std::to_string(lua_tonumber(L, -1)) + ")";
    } else {
      why = std::string("error with a ") + lua_typename(L, lua_type(L, -1)) + " value";
    }
    throw RuntimeError(where_, "expression " + quoted() + " failed: " + why);
  }
  try {
    return to_json(L, -1, 0);
  } catch (const ConversionError& e) {
    throw RuntimeError(where_, "expression " + quoted() + " returned " + e.what +
                                   (e.where.empty() ? "" : " (at result" + e.where + ")"));
  }
}

std::optional<std::string> Expression::syntax_error(std::string_view source) {
  detail::LuaSandbox sandbox(SandboxLimits{});
  return compile(sandbox.L, std::string(source));
}

bool Expression::is_lua_name(std::string_view name) noexcept {
  return is_identifier(name) && std::find(lua_keywords.begin(), lua_keywords.end(), name) == lua_keywords.end();
}

std::string Expression::quote(std::string_view source) {
  constexpr std::size_t longest = 160;
  std::string flat;
  flat.reserve(std::min(source.size(), longest) + 2);
  bool space = false;
  for (const char c : source) {
    if (c == '\n' || c == '\r' || c == '\t' || c == ' ') {
      space = !flat.empty();
      continue;
    }
    if (space) flat += ' ';
    space = false;
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      std::array<char, 8> escaped{};
      std::snprintf(escaped.data(), escaped.size(), "\\x%02x", u);
      flat += escaped.data();
    } else {
      flat += c;
    }
    if (flat.size() > longest) break;
  }
  if (flat.size() > longest) flat = flat.substr(0, longest - 3) + "...";
  return "'" + flat + "'";
}

}  // namespace tandem::states
