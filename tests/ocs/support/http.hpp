#pragma once
// Test support: a blocking HTTP client for the station's API (Boost.Beast, in http.cpp alone).

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "tandem/core/value.hpp"

namespace tandem::ocs::testing {

struct HttpReply {
  int status = 0;  ///< 0 when the request failed (see error)
  std::string body;
  std::map<std::string, std::string> headers;  ///< names in lower case
  std::string error;

  /// The body as JSON (discarded when it is not JSON).
  [[nodiscard]] Value json() const { return Value::parse(body, nullptr, false); }
  [[nodiscard]] std::string header(const std::string& name) const {
    const auto it = headers.find(name);
    return it == headers.end() ? std::string() : it->second;
  }
};

using Headers = std::vector<std::pair<std::string, std::string>>;

/// One request to 127.0.0.1:port; `token` becomes "Authorization: Bearer TOKEN" when not empty.
[[nodiscard]] HttpReply http(std::uint16_t port, const std::string& method, const std::string& target,
                             const std::string& token = {}, const std::string& body = {}, Headers headers = {});
/// The same with a JSON body.
[[nodiscard]] HttpReply http_json(std::uint16_t port, const std::string& method, const std::string& target,
                                  const std::string& token, const Value& body, Headers headers = {});

}  // namespace tandem::ocs::testing
