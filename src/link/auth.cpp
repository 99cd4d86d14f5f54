#include "tandem/link/auth.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "tandem/core/error.hpp"

namespace tandem::link {
namespace {

[[nodiscard]] bool is_token_char(char c) noexcept {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' || c == '_' ||
         c == '~' || c == '+' || c == '/' || c == '=' || c == '-';
}

[[nodiscard]] bool is_space(char c) noexcept {
  return c == ' ' || c == '\t' || c == '\r';
}

[[nodiscard]] std::string_view trim(std::string_view s) noexcept {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

/// The next word of `line`, removed from it.
[[nodiscard]] std::string_view next_word(std::string_view& line) noexcept {
  line = trim(line);
  std::size_t end = 0;
  while (end < line.size() && !is_space(line[end])) ++end;
  const std::string_view word = line.substr(0, end);
  line.remove_prefix(end);
  return word;
}

/// Calls `f(line_number, line)` for every line that is not empty nor a comment.
template <class F>
void for_each_line(std::string_view text, bool semicolons, F&& f) {
  std::size_t number = 0;
  while (!text.empty()) {
    std::size_t end = 0;
    while (end < text.size() && text[end] != '\n' && !(semicolons && text[end] == ';')) ++end;
    std::string_view line = text.substr(0, end);
    text.remove_prefix(end < text.size() ? end + 1 : end);
    ++number;
    if (const auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    line = trim(line);
    if (!line.empty()) f(number, line);
  }
}

[[nodiscard]] std::string read_file(const std::filesystem::path& file, std::string_view what) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(std::string(what) + " " + file.string() + ": cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

[[nodiscard]] std::string token_problem(std::string_view token) {
  if (token.size() < min_token_length) {
    return "a token needs at least " + std::to_string(min_token_length) + " characters, this one has " +
           std::to_string(token.size());
  }
  for (const char c : token) {
    if (!is_token_char(c)) return "a token may hold only letters, digits and . _ ~ + / = -";
  }
  return {};
}

TokenStore parse_tokens(std::string_view text, std::string_view origin, bool semicolons) {
  TokenStore store;
  for_each_line(text, semicolons, [&](std::size_t number, std::string_view line) {
    const std::string where = std::string(origin) + (semicolons ? " entry " : " line ") + std::to_string(number);
    const std::string_view token = next_word(line);
    const std::string_view role_text = next_word(line);
    const auto role = parse_role(role_text);
    if (role_text.empty()) throw Error(where + ": a token needs a role (observer, operator or supervisor)");
    if (!role) {
      throw Error(where + ": unknown role \"" + std::string(role_text) + "\" (observer, operator or supervisor)");
    }
    try {
      store.add(std::string(token), *role, std::string(trim(line)));
    } catch (const Error& e) {
      throw Error(where + ": " + e.what());
    }
  });
  return store;
}

}  // namespace

bool constant_time_equal(std::string_view a, std::string_view b) noexcept {
  const std::size_t n = a.size() > b.size() ? a.size() : b.size();
  std::size_t diff = a.size() ^ b.size();
  for (std::size_t i = 0; i < n; ++i) {
    const auto x = i < a.size() ? static_cast<unsigned char>(a[i]) : 0u;
    const auto y = i < b.size() ? static_cast<unsigned char>(b[i]) : 0u;
    diff |= static_cast<std::size_t>(x ^ y);
  }
  return diff == 0;
}

TokenStore TokenStore::parse(std::string_view text, std::string_view origin) {
  return parse_tokens(text, origin, false);
}

TokenStore TokenStore::load(const std::filesystem::path& file) {
  TokenStore store = parse_tokens(read_file(file, "tokens file"), "tokens file " + file.string(), false);
  std::error_code ec;
  const auto perms = std::filesystem::status(file, ec).permissions();
  using std::filesystem::perms;
  if (!ec && (perms & (perms::group_read | perms::others_read)) != perms::none) {
    store.warnings_.push_back("tokens file " + file.string() +
                              " may be read by other users of this machine; make it private (chmod 600)");
  }
  return store;
}

std::optional<TokenStore> TokenStore::from_environment(const char* variable) {
  const char* value = std::getenv(variable);  // NOLINT(concurrency-mt-unsafe): read once at start-up
  if (value == nullptr) return std::nullopt;
  return parse_tokens(value, std::string("environment variable ") + variable, true);
}

void TokenStore::add(std::string token, Role role, std::string name) {
  if (const std::string problem = token_problem(token); !problem.empty()) throw Error(problem);
  if (authenticate(token)) throw Error("this token is given twice");
  if (name.empty()) name = std::string(to_string(role));
  entries_.push_back({std::move(token), Grant{role, std::move(name)}});
}

std::optional<Grant> TokenStore::authenticate(std::string_view token) const {
  std::size_t found = entries_.size();
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    const bool match = constant_time_equal(entries_[i].token, token);
    // Select without a branch on the outcome of the comparison.
    const std::size_t mask = std::size_t{0} - static_cast<std::size_t>(match);
    found = (found & ~mask) | (i & mask);
  }
  if (found == entries_.size()) return std::nullopt;
  return entries_[found].grant;
}

std::string load_client_token(const std::filesystem::path& file) {
  std::string token;
  const std::string text = read_file(file, "token file");
  for_each_line(text, false, [&](std::size_t, std::string_view line) {
    if (token.empty()) token = std::string(next_word(line));
  });
  if (token.empty()) throw Error("token file " + file.string() + ": holds no token");
  return token;
}

std::optional<std::string> client_token_from_environment(const char* variable) {
  const char* value = std::getenv(variable);  // NOLINT(concurrency-mt-unsafe): read once at start-up
  if (value == nullptr) return std::nullopt;
  std::string_view text(value);
  const std::string_view token = next_word(text);
  if (token.empty()) return std::nullopt;
  return std::string(token);
}

std::optional<Role> required_role(MessageType type) noexcept {
  switch (type) {
    case MessageType::attach:
    case MessageType::sync:
    case MessageType::structure_request:
    case MessageType::userdata_request: return Role::observer;
    case MessageType::autonomy:
    case MessageType::confirm:
    case MessageType::force:
    case MessageType::pause:
    case MessageType::resume:
    case MessageType::repeat:
    case MessageType::preempt:
    case MessageType::breakpoint:
    case MessageType::input: return Role::operator_;
    case MessageType::start:
    case MessageType::lock:
    case MessageType::unlock:
    case MessageType::switch_: return Role::supervisor;
    default: return std::nullopt;
  }
}

Permission authorize(Role role, MessageType type) {
  const auto needed = required_role(type);
  const std::string name(name_of(type));
  if (!needed) {
    if (type == MessageType::hello) return {false, "hello is the first message only; this session is open already"};
    return {false, "\"" + name + "\" is sent by robots, not by operators"};
  }
  if (static_cast<std::uint8_t>(role) >= static_cast<std::uint8_t>(*needed)) return {true, {}};
  if (role == Role::observer) {
    return {false, "refused: an observer commands nothing; \"" + name + "\" needs the " +
                       std::string(to_string(*needed)) + " role"};
  }
  return {false, "refused: \"" + name + "\" needs the " + std::string(to_string(*needed)) + " role, this session has " +
                     std::string(to_string(role))};
}

Permission authorize(Role role, const Message& message) {
  return authorize(role, type_of(message));
}

}  // namespace tandem::link
