#pragma once
// Authentication and roles (docs/protocol.md, "Tokens and roles").
//
// A robot knows its tokens from a file or from an environment variable, never from the command
// line (where `ps` shows it to everybody). One token per line:
//
//     # token                              role        name (optional, the rest of the line)
//     3f9a0c2e6b7d41e8a5c0f2d9e4b1a7c3     supervisor  Alice (behavior supervisor)
//     b8e1d4c7a2f5093e6d1c8b4a7f2e5d90     operator    Bob
//     0c7d2e9f4a1b8c3d6e5f0a9b2c7d4e1f     observer
//
// Tokens are at least 16 characters of [A-Za-z0-9._~+/=-]; `#` starts a comment; the variable
// (TANDEM_TOKENS by default) holds the same lines, separated by newlines or ';'. A client reads
// its own token from a file (the first word of the first line that is no comment) or from
// TANDEM_TOKEN.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tandem/link/message.hpp"

namespace tandem::link {

inline constexpr std::size_t min_token_length = 16;
inline constexpr const char* tokens_variable = "TANDEM_TOKENS";
inline constexpr const char* token_variable = "TANDEM_TOKEN";

/// Whether `a` equals `b`, in a time that depends on their lengths only, never on where they differ.
[[nodiscard]] bool constant_time_equal(std::string_view a, std::string_view b) noexcept;

/// Who a token belongs to and what it may do.
struct Grant {
  Role role = Role::observer;
  std::string name;
  friend bool operator==(const Grant&, const Grant&) = default;
};

class TokenStore {
public:
  TokenStore() = default;

  /// Parses token lines; throws tandem::Error naming `origin` and the line for any mistake
  /// (a short token, an unknown role, a token given twice).
  [[nodiscard]] static TokenStore parse(std::string_view text, std::string_view origin = "tokens");
  /// Reads a tokens file; throws tandem::Error when it cannot be read or parsed. A file that other
  /// users may read is accepted with a warning (see warnings()).
  [[nodiscard]] static TokenStore load(const std::filesystem::path& file);
  /// The tokens in the environment variable, nullopt when it is not set; throws like parse().
  [[nodiscard]] static std::optional<TokenStore> from_environment(const char* variable = tokens_variable);

  /// Adds a token; throws tandem::Error when it is too short, has a forbidden character, or is known.
  void add(std::string token, Role role, std::string name = {});

  /// The grant of `token`, nullopt when unknown. Every known token is compared, each in constant
  /// time, so the time taken says nothing about which token matched or how much of one did.
  [[nodiscard]] std::optional<Grant> authenticate(std::string_view token) const;

  [[nodiscard]] std::size_t size() const noexcept { return entries_.size(); }
  [[nodiscard]] bool empty() const noexcept { return entries_.empty(); }
  /// Things worth telling the robot's owner that do not prevent use (a file readable by others).
  [[nodiscard]] const std::vector<std::string>& warnings() const noexcept { return warnings_; }

private:
  struct Entry {
    std::string token;
    Grant grant;
  };
  std::vector<Entry> entries_;
  std::vector<std::string> warnings_;
};

/// A client's token from a file: the first word of the first line that is no comment; throws
/// tandem::Error when the file cannot be read or holds no token.
[[nodiscard]] std::string load_client_token(const std::filesystem::path& file);
/// A client's token from the environment variable, nullopt when it is not set or empty.
[[nodiscard]] std::optional<std::string> client_token_from_environment(const char* variable = token_variable);

/// The role a message needs: nullopt for messages no client may send once connected (hello, and
/// everything robots send).
[[nodiscard]] std::optional<Role> required_role(MessageType type) noexcept;

/// Whether a client with `role` may send a message, and if not, why (in words for the operator).
struct Permission {
  bool allowed = false;
  std::string reason;  ///< "" when allowed
  explicit operator bool() const noexcept { return allowed; }
};
[[nodiscard]] Permission authorize(Role role, MessageType type);
[[nodiscard]] Permission authorize(Role role, const Message& message);

}  // namespace tandem::link
