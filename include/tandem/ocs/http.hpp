#pragma once
// HTTP as the station sees it, without the transport: requests and responses as plain data, URL
// decoding, and the static files of the browser UI (content types; nothing outside the UI
// directory is ever served, however the path is spelled).

#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "tandem/core/value.hpp"

namespace tandem::ocs {

struct HttpRequest {
  std::string method;                          ///< "GET", "PUT", ...
  std::string target;                          ///< as sent: "/api/library/a%20b.yaml?x=1"
  std::string path;                            ///< decoded, without the query: "/api/library/a b.yaml"
  std::map<std::string, std::string> query;    ///< decoded
  std::map<std::string, std::string> headers;  ///< names in lower case
  std::string body;
  std::string peer;  ///< "127.0.0.1:51234"

  /// The header's value ("" when absent); `name` in lower case.
  [[nodiscard]] std::string header(std::string_view name) const;
  /// The token of "Authorization: Bearer TOKEN", "" when there is none.
  [[nodiscard]] std::string bearer_token() const;
};

struct HttpResponse {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;

  /// A JSON response (the body printed with two-space indentation and a final newline).
  [[nodiscard]] static HttpResponse json(int status, const Value& body);
  /// {"error": message} with `status`, plus the fields of `extra` (an object).
  [[nodiscard]] static HttpResponse error(int status, const std::string& message, const Value& extra = Value::object());
};

/// Answers a request; call it exactly once, from any thread.
using Respond = std::function<void(HttpResponse)>;

/// "%41b+c" -> "Ab+c" (the path) or "Ab c" (`plus_is_space`, a query); nullopt for a broken
/// escape or a NUL byte.
[[nodiscard]] std::optional<std::string> percent_decode(std::string_view text, bool plus_is_space = false);
/// Splits a target into its decoded path and query; nullopt when either does not decode.
[[nodiscard]] std::optional<std::pair<std::string, std::map<std::string, std::string>>> split_target(
    std::string_view target);

/// The file of the UI directory `root` that serves the decoded URL path `path`: "/" and
/// directories give their index.html. nullopt when there is none, or when the path would leave
/// `root` in any way ("..", a symbolic link pointing outside, a backslash, a hidden file).
[[nodiscard]] std::optional<std::filesystem::path> static_file(const std::filesystem::path& root,
                                                               std::string_view path);
/// The Content-Type of a file by its extension ("text/html; charset=utf-8", ...);
/// "application/octet-stream" for an unknown one.
[[nodiscard]] std::string_view content_type_of(const std::filesystem::path& file) noexcept;

}  // namespace tandem::ocs
