// The tests' HTTP client: plain Boost.Beast, synchronous, one connection per request.

#include "ocs/support/http.hpp"

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <chrono>

namespace tandem::ocs::testing {

namespace beast = boost::beast;
namespace http_ = beast::http;
namespace net = boost::asio;

HttpReply http(std::uint16_t port, const std::string& method, const std::string& target, const std::string& token,
               const std::string& body, Headers headers) {
  HttpReply reply;
  try {
    net::io_context ioc;
    beast::tcp_stream stream(ioc);
    stream.expires_after(std::chrono::seconds(60));
    stream.connect(net::ip::tcp::endpoint(net::ip::make_address("127.0.0.1"), port));
    http_::request<http_::string_body> req{http_::string_to_verb(method), target, 11};
    req.set(http_::field::host, "127.0.0.1:" + std::to_string(port));
    if (!token.empty()) req.set(http_::field::authorization, "Bearer " + token);
    for (const auto& [k, v] : headers) req.set(k, v);
    req.body() = body;
    req.prepare_payload();
    http_::write(stream, req);
    beast::flat_buffer buffer;
    http_::response_parser<http_::string_body> parser;
    parser.body_limit(std::size_t{64} << 20);
    if (req.method() == http_::verb::head) parser.skip(true);
    http_::read(stream, buffer, parser);
    auto res = parser.release();
    reply.status = static_cast<int>(res.result_int());
    reply.body = std::move(res.body());
    for (const auto& field : res) {
      std::string name(field.name_string());
      for (auto& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      reply.headers[name] = std::string(field.value());
    }
    beast::error_code ec;
    stream.socket().shutdown(net::ip::tcp::socket::shutdown_both, ec);
  } catch (const std::exception& e) {
    reply.status = 0;
    reply.error = e.what();
  }
  return reply;
}

HttpReply http_json(std::uint16_t port, const std::string& method, const std::string& target, const std::string& token,
                    const Value& body, Headers headers) {
  headers.emplace_back("Content-Type", "application/json");
  return http(port, method, target, token, body.dump(), std::move(headers));
}

}  // namespace tandem::ocs::testing
