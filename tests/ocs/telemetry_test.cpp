// Telemetry end to end: a state publishes a topic far faster than the link may carry it; the
// onboard sends each topic at most once per period and always its latest value; the station keeps
// the latest value of each topic, forwards it to its clients, replays it to a client that connects
// later, and answers GET /api/telemetry with it.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <mutex>

#include "link/support/probes.hpp"
#include "tandem/model/yaml.hpp"
#include "tandem/ocs/station.hpp"
#include "tandem/onboard/onboard.hpp"
#include "tandem/states/generic.hpp"

using namespace tandem;
using namespace std::chrono_literals;
using link::testing::eventually;

namespace {

std::atomic<int> published{0};

/// Publishes "test/counter" {"n": 1, 2, ...} on every tick, and "test/once" when it starts.
class Publisher final : public State {
public:
  explicit Publisher(const Parameters& p) : count_(p.get<int>("count")) {}
  static StateSpec spec() {
    return {.description = "Publishes a counter on every tick.",
            .outcomes = {"done"},
            .parameters = {{.name = "count", .type = ParamType::integer, .default_value = 100, .doc = "how many"}}};
  }
  void on_enter(Context& ctx) override { ctx.publish("test/once", Value{{"hello", "station"}}); }
  Outcome execute(Context& ctx) override {
    ctx.publish("test/counter", Value{{"n", ++n_}});
    published = n_;
    return n_ >= count_ ? ctx.outcome("done") : Outcome::none();
  }

private:
  int count_;
  int n_ = 0;
};

const std::string kPublishing = R"(format: 1
name: Publishing
description: Publishes telemetry fast.
author: Tandem tests
date: "2026-12-13"
interface:
  outcomes: [finished]
root:
  container: state_machine
  initial: publish
  states:
    - name: publish
      implementation: Publisher
      parameters: {count: 300}
      transitions: {done: hold}
      rate: 1000
    - name: hold
      implementation: Wait
      parameters: {seconds: 600}
      transitions: {done: finished}
)";

/// Every telemetry message a client of the station received, in order.
class Client {
public:
  explicit Client(std::uint16_t port) {
    link::ClientOptions o;
    o.port = port;
    o.token = link::testing::kSupervisorToken;
    o.encoding = link::Encoding::json;  // as browsers connect
    link::ClientCallbacks cb;
    cb.on_message = [this](link::Message m) {
      if (auto* t = std::get_if<link::Telemetry>(&m)) {
        const std::lock_guard lock(mutex_);
        received_.push_back(*t);
      }
    };
    client_ = std::make_unique<link::WebSocketClient>(std::move(o), std::move(cb));
    client_->start();
  }
  ~Client() { client_->stop(); }
  [[nodiscard]] std::vector<link::Telemetry> received() const {
    const std::lock_guard lock(mutex_);
    return received_;
  }
  [[nodiscard]] std::vector<link::Telemetry> of(const std::string& topic) const {
    std::vector<link::Telemetry> out;
    for (auto& t : received()) {
      if (t.topic == topic) out.push_back(t);
    }
    return out;
  }
  link::WebSocketClient& link() { return *client_; }

private:
  mutable std::mutex mutex_;
  std::vector<link::Telemetry> received_;
  std::unique_ptr<link::WebSocketClient> client_;
};

/// GET `path` from the station with the operator's token; the response body.
std::string http_get(std::uint16_t port, const std::string& path) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(port);
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    ::close(fd);
    return "";
  }
  const std::string request = "GET " + path + " HTTP/1.1\r\nHost: 127.0.0.1\r\nAuthorization: Bearer " +
                              link::testing::kOperatorToken + "\r\nConnection: close\r\n\r\n";
  (void)!::write(fd, request.data(), request.size());
  std::string response;
  char buffer[4096];
  for (ssize_t n; (n = ::read(fd, buffer, sizeof buffer)) > 0;) response.append(buffer, static_cast<std::size_t>(n));
  ::close(fd);
  const auto body = response.find("\r\n\r\n");
  return body == std::string::npos ? "" : response.substr(body + 4);
}

class Telemetry : public ::testing::Test {
protected:
  void SetUp() override {
    dir_ = std::filesystem::path(::testing::TempDir()) / ("telemetry-" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_ / "robot");
    model::write_file_atomically(dir_ / "robot" / "publishing.yaml", kPublishing);
    auto registry = std::make_shared<StateRegistry>();
    states::register_generic_states(*registry);
    registry->add<Publisher>("Publisher");
    onboard::Options o;
    o.server.port = 0;
    o.server.robot = "publisher";
    o.server.tokens = link::testing::test_tokens();
    o.library = {dir_ / "robot"};
    o.telemetry_period = 100ms;
    o.log = [](Severity, const std::string&) {};
    robot_ = std::make_unique<onboard::Onboard>(clock_, registry, std::move(o));
    robot_->run_in_thread();
    ocs::StationOptions s;
    link::ClientOptions to_robot;
    to_robot.port = robot_->port();
    to_robot.token = link::testing::kSupervisorToken;
    s.robot = to_robot;
    s.server.tokens = link::testing::test_tokens();
    s.library = dir_ / "station";
    s.log = [](Severity, const std::string&) {};
    station_ = std::make_unique<ocs::Station>(registry, std::move(s));
    ASSERT_TRUE(eventually([&] { return station_->connected(); }));
  }
  void TearDown() override {
    station_.reset();
    if (robot_) robot_->stop();
    robot_.reset();
    std::filesystem::remove_all(dir_);
  }

  void start(Client& c) {
    ASSERT_TRUE(eventually([&] { return c.link().connected(); }));
    link::Start start;
    start.behavior = "Publishing";
    std::atomic<bool> accepted{false};
    c.link().send(std::move(start), [&](const link::CommandFeedback& f) { accepted = f.accepted; });
    ASSERT_TRUE(eventually([&] { return accepted.load(); }));
  }

  SteadyClock clock_;
  std::filesystem::path dir_;
  std::unique_ptr<onboard::Onboard> robot_;
  std::unique_ptr<ocs::Station> station_;
};

}  // namespace

TEST_F(Telemetry, EachTopicGoesAtMostOncePerPeriodAndItsLatestValueAlwaysArrives) {
  Client c(station_->port());
  published = 0;
  start(c);
  // 300 values at 1 kHz take 0.3 s: at one value per 100 ms a handful go, the last one among them.
  ASSERT_TRUE(eventually([&] {
    const auto got = c.of("test/counter");
    return !got.empty() && got.back().data["n"] == 300;
  })) << c.of("test/counter").size()
      << " values, the last " << (c.of("test/counter").empty() ? "none" : c.of("test/counter").back().data.dump());
  EXPECT_EQ(published.load(), 300);
  const auto got = c.of("test/counter");
  EXPECT_LE(got.size(), 20u) << "the link carried far more than one value per period";
  for (std::size_t i = 1; i < got.size(); ++i) {
    EXPECT_LT(got[i - 1].data["n"].get<int>(), got[i].data["n"].get<int>()) << "values arrive in order";
  }
  ASSERT_EQ(c.of("test/once").size(), 1u);
  EXPECT_EQ(c.of("test/once")[0].data, (Value{{"hello", "station"}}));
}

TEST_F(Telemetry, AClientThatConnectsLaterGetsTheLatestValueOfEveryTopic) {
  {
    Client first(station_->port());
    start(first);
    ASSERT_TRUE(eventually([&] {
      const auto got = first.of("test/counter");
      return !got.empty() && got.back().data["n"] == 300;
    }));
  }
  Client later(station_->port());
  ASSERT_TRUE(eventually([&] { return later.received().size() >= 2; }));
  EXPECT_EQ(later.of("test/counter").at(0).data["n"], 300);
  EXPECT_EQ(later.of("test/once").at(0).data["hello"], "station");

  const Value body = Value::parse(http_get(station_->port(), "/api/telemetry"), nullptr, false);
  ASSERT_TRUE(body.is_object()) << body.dump();
  EXPECT_EQ(body["test/counter"]["n"], 300);
  EXPECT_EQ(body["test/once"], (Value{{"hello", "station"}}));
}
