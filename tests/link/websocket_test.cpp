// The WebSocket transport over real sockets on 127.0.0.1, ephemeral ports: handshake, roles,
// encodings, several clients, duplicates, reconnects, and a client that does not read.

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <future>
#include <memory>
#include <thread>

#include "link/support/probes.hpp"
#include "link/support/raw_websocket.hpp"
#include "tandem/core/error.hpp"
#include "tandem/link/codec.hpp"
#include "tandem/link/websocket.hpp"

namespace tandem::link {
namespace {

using namespace std::chrono_literals;
using testing::ClientProbe;
using testing::eventually;
using testing::kObserverToken;
using testing::kOperatorToken;
using testing::kSupervisorToken;
using testing::Opcode;
using testing::RawFrame;
using testing::RawWebSocket;
using testing::ServerProbe;

/// Sends hello on a raw socket and returns the answer, decoded.
[[nodiscard]] std::optional<Message> greet(RawWebSocket& ws, const Hello& hello, Encoding frame) {
  EXPECT_TRUE(ws.upgraded());
  ws.send(frame == Encoding::json ? Opcode::text : Opcode::binary, encode(hello, frame));
  const auto answer = ws.receive();
  if (!answer) return std::nullopt;
  Decoded d = decode(answer->payload, answer->opcode == Opcode::text ? Encoding::json : Encoding::msgpack);
  if (!d) return std::nullopt;
  return std::move(d).message();
}

[[nodiscard]] std::optional<Message> decoded(const std::optional<RawFrame>& frame) {
  if (!frame || (frame->opcode != Opcode::text && frame->opcode != Opcode::binary)) return std::nullopt;
  Decoded d = decode(frame->payload, frame->opcode == Opcode::text ? Encoding::json : Encoding::msgpack);
  if (!d) return std::nullopt;
  return std::move(d).message();
}

TEST(WebSocket, HandshakeGrantsTheTokensRole) {
  ServerProbe server_probe;
  WebSocketServer server(testing::server_options(), server_probe.callbacks());
  ASSERT_NE(server.port(), 0);
  ClientProbe client_probe;
  WebSocketClient client(testing::client_options(server.port(), kOperatorToken), client_probe.callbacks());
  client.start();

  const auto welcome = client_probe.connected.pop();
  ASSERT_TRUE(welcome.has_value());
  EXPECT_EQ(welcome->version, protocol_version);
  EXPECT_EQ(welcome->role, Role::operator_);
  EXPECT_EQ(welcome->robot, "rescue-1");

  const auto opened = server_probe.opened.pop();
  ASSERT_TRUE(opened.has_value());
  EXPECT_EQ(opened->role, Role::operator_);
  EXPECT_EQ(opened->user, "Bob");
  EXPECT_EQ(opened->client, "test client");
  EXPECT_EQ(opened->encoding, Encoding::msgpack);
  EXPECT_EQ(opened->id, welcome->session);
  EXPECT_EQ(opened->peer.rfind("127.0.0.1:", 0), 0u) << opened->peer;
  EXPECT_TRUE(client.connected());
  ASSERT_TRUE(client.welcome().has_value());
  EXPECT_EQ(client.welcome()->session, welcome->session);

  const auto sessions = server.sessions();
  ASSERT_EQ(sessions.size(), 1u);
  EXPECT_EQ(sessions[0].user, "Bob");
  EXPECT_EQ(server.stats().sessions_opened, 1u);
}

// An owner whose callbacks use the client (the station sends commands of its own when it connects)
// must have stored it before any callback can run: nothing happens on the network before start().
TEST(WebSocket, NothingConnectsBeforeStartSoCallbacksMayUseTheClient) {
  ServerProbe server_probe;
  WebSocketServer server(testing::server_options(), server_probe.callbacks());
  ClientProbe probe;
  std::unique_ptr<WebSocketClient> client;
  std::atomic<CommandId> sent{0};
  ClientCallbacks callbacks = probe.callbacks();
  callbacks.on_connected = [&](const Welcome&) { sent = client->send(Attach{}); };
  client =
      std::make_unique<WebSocketClient>(testing::client_options(server.port(), kOperatorToken), std::move(callbacks));
  EXPECT_FALSE(server_probe.opened.pop(std::chrono::milliseconds(300)).has_value()) << "connected before start()";
  EXPECT_FALSE(client->connected());

  client->start();
  const auto received = server_probe.messages.pop();
  ASSERT_TRUE(received.has_value()) << "the Attach sent from on_connected did not arrive";
  EXPECT_TRUE(std::holds_alternative<Attach>(received->second));
  EXPECT_EQ(command_id_of(received->second), sent.load());
  client->stop();
}

TEST(WebSocket, CommandsTravelAndFeedbackComesBack) {
  ServerProbe server_probe;
  WebSocketServer* server_ptr = nullptr;
  server_probe.on_message = [&](const SessionInfo& s, const Message& m) {
    server_ptr->send(s.id, CommandFeedback::accept(*command_id_of(m)));
  };
  WebSocketServer server(testing::server_options(), server_probe.callbacks());
  server_ptr = &server;
  ClientProbe client_probe;
  WebSocketClient client(testing::client_options(server.port(), kSupervisorToken), client_probe.callbacks());
  client.start();

  std::promise<CommandFeedback> answered;
  const Start start{0,
                    "patrol",
                    "sha256:ab",
                    Patch{Value::array({{{"op", "remove"}, {"path", "/x"}}})},
                    {{"speed", 1.5}},
                    Value::object(),
                    Autonomy::low};
  const CommandId id = client.send(start, [&](const CommandFeedback& f) { answered.set_value(f); });
  EXPECT_NE(id, 0u) << "the client gives the command an id";
  EXPECT_LE(id, max_command_id);
  auto future = answered.get_future();
  ASSERT_EQ(future.wait_for(testing::kPatience), std::future_status::ready);
  const CommandFeedback feedback = future.get();
  EXPECT_EQ(feedback.command, id);
  EXPECT_TRUE(feedback.accepted);

  const auto received = server_probe.messages.pop();
  ASSERT_TRUE(received.has_value());
  Start expected = start;
  expected.id = id;
  EXPECT_EQ(received->second, Message(expected)) << "arrives whole";
  EXPECT_TRUE(eventually([&] { return client.outstanding() == 0; }));
  EXPECT_EQ(client_probe.next<CommandFeedback>()->command, id) << "feedback is also delivered as a message";
}

TEST(WebSocket, SeveralClientsEachInItsEncoding) {
  ServerProbe server_probe;
  WebSocketServer server(testing::server_options(), server_probe.callbacks());
  ClientProbe json_probe, msgpack_probe;
  WebSocketClient json(testing::client_options(server.port(), kObserverToken, Encoding::json), json_probe.callbacks());
  json.start();
  WebSocketClient msgpack(testing::client_options(server.port(), kOperatorToken), msgpack_probe.callbacks());
  msgpack.start();
  RawWebSocket raw_json(server.port());
  RawWebSocket raw_msgpack(server.port());
  ASSERT_TRUE(greet(raw_json, Hello{protocol_version, kObserverToken, "raw", Encoding::json}, Encoding::msgpack));
  ASSERT_TRUE(greet(raw_msgpack, Hello{protocol_version, kObserverToken, "raw", Encoding::msgpack}, Encoding::json));
  ASSERT_TRUE(eventually([&] { return server.sessions().size() == 4; }));

  server.broadcast(Transition{state_id_of("/patrol/go"), 1});
  server.broadcast(Heartbeat{3, 99, Autonomy::high});
  for (ClientProbe* probe : {&json_probe, &msgpack_probe}) {
    const auto t = probe->next<Transition>();
    ASSERT_TRUE(t.has_value());
    EXPECT_EQ(*t, (Transition{state_id_of("/patrol/go"), 1}));
    EXPECT_EQ(probe->next<Heartbeat>(), (Heartbeat{3, 99, Autonomy::high}));
  }
  // Whatever the hello came in, the session gets what it chose: JSON in text frames, MessagePack in binary.
  const auto text = raw_json.receive();
  ASSERT_TRUE(text.has_value());
  EXPECT_EQ(text->opcode, Opcode::text);
  EXPECT_EQ(Value::parse(text->payload)["type"], "transition");
  const auto binary = raw_msgpack.receive();
  ASSERT_TRUE(binary.has_value());
  EXPECT_EQ(binary->opcode, Opcode::binary);
  EXPECT_EQ(binary->payload.size(), 8u) << "the compact transition on the wire";
}

TEST(WebSocket, CommandsBeyondTheRoleAreRefusedWithFeedback) {
  ServerProbe server_probe;
  WebSocketServer server(testing::server_options(), server_probe.callbacks());
  ClientProbe observer_probe, operator_probe, supervisor_probe;
  WebSocketClient observer(testing::client_options(server.port(), kObserverToken), observer_probe.callbacks());
  observer.start();
  WebSocketClient op(testing::client_options(server.port(), kOperatorToken, Encoding::json),
                     operator_probe.callbacks());
  op.start();
  WebSocketClient supervisor(testing::client_options(server.port(), kSupervisorToken), supervisor_probe.callbacks());
  supervisor.start();
  ASSERT_TRUE(eventually([&] { return server.sessions().size() == 3; }));

  const CommandId pause = observer.send(Pause{});
  const auto refused = observer_probe.next<CommandFeedback>();
  ASSERT_TRUE(refused.has_value());
  EXPECT_EQ(refused->command, pause);
  EXPECT_FALSE(refused->accepted);
  EXPECT_EQ(refused->reason, "refused: an observer commands nothing; \"pause\" needs the operator role");

  const CommandId sync = observer.send(Sync{});  // observers may ask
  const CommandId switch_id = op.send(Switch{0, 1, Document{{{"name", "patrol"}}}, ""});
  const auto op_refused = operator_probe.next<CommandFeedback>();
  ASSERT_TRUE(op_refused.has_value());
  EXPECT_EQ(op_refused->command, switch_id);
  EXPECT_EQ(op_refused->reason, "refused: \"switch\" needs the supervisor role, this session has operator");
  const CommandId allowed = supervisor.send(Switch{0, 1, Document{{{"name", "patrol"}}}, ""});

  std::vector<CommandId> delivered;
  for (int i = 0; i < 2; ++i) {
    const auto m = server_probe.messages.pop();
    ASSERT_TRUE(m.has_value());
    delivered.push_back(*command_id_of(m->second));
  }
  std::sort(delivered.begin(), delivered.end());
  std::vector<CommandId> expected{sync, allowed};
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(delivered, expected) << "only what the roles allow reaches the robot";
  EXPECT_EQ(server.stats().commands_refused, 2u);
  EXPECT_TRUE(server_probe.log.contains("needs the supervisor role")) << server_probe.log.text();
}

TEST(WebSocket, AWrongTokenIsRefusedLoggedAndNotRetried) {
  ServerProbe server_probe;
  WebSocketServer server(testing::server_options(), server_probe.callbacks());
  ClientProbe probe;
  const std::string wrong = "ffffffffffffffffffffffffffffffff";
  WebSocketClient client(testing::client_options(server.port(), wrong), probe.callbacks());
  client.start();
  const auto refusal = probe.refused.pop();
  ASSERT_TRUE(refusal.has_value());
  EXPECT_EQ(refusal->code, RefusalCode::token);
  EXPECT_EQ(refusal->reason, "unknown token");
  ASSERT_TRUE(eventually([&] { return server_probe.log.contains("refused connection from 127.0.0.1:"); }))
      << server_probe.log.text();
  EXPECT_TRUE(server_probe.log.contains("unknown token"));
  EXPECT_FALSE(server_probe.log.contains(wrong)) << "the log never shows a token";
  EXPECT_EQ(server_probe.opened.total(), 0u);
  // A client retrying would be refused again within a few reconnect delays of 10 ms.
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(server.stats().handshakes_refused, 1u);
  EXPECT_EQ(probe.refused.total(), 1u);
  EXPECT_FALSE(client.connected());
  EXPECT_EQ(client.stats().connections, 0u);
}

TEST(WebSocket, NoHelloInTimeIsRefused) {
  ServerProbe server_probe;
  auto options = testing::server_options();
  options.hello_timeout = 200ms;
  WebSocketServer server(options, server_probe.callbacks());
  RawWebSocket silent(server.port());
  ASSERT_TRUE(silent.upgraded());
  const auto refusal = decoded(silent.receive());
  ASSERT_TRUE(refusal.has_value());
  ASSERT_TRUE(std::holds_alternative<Refusal>(*refusal));
  EXPECT_EQ(std::get<Refusal>(*refusal).code, RefusalCode::timeout);
  EXPECT_EQ(std::get<Refusal>(*refusal).reason, "no hello within 200 ms of connecting");
  EXPECT_TRUE(silent.wait_closed()) << "then the connection ends";
  EXPECT_TRUE(server_probe.log.contains("refused connection from"));

  // Without even a WebSocket upgrade, the connection is simply dropped.
  RawWebSocket tcp_only(server.port(), false);
  ASSERT_TRUE(tcp_only.connected());
  EXPECT_TRUE(tcp_only.wait_closed());
  EXPECT_TRUE(eventually([&] { return server_probe.log.contains("no WebSocket upgrade"); }));
}

TEST(WebSocket, TheFirstMessageMustBeAValidHelloOfThisVersion) {
  ServerProbe server_probe;
  WebSocketServer server(testing::server_options(), server_probe.callbacks());
  const auto refusal_of = [&](Opcode opcode, const std::string& first) -> std::optional<Refusal> {
    RawWebSocket ws(server.port());
    EXPECT_TRUE(ws.upgraded());
    ws.send(opcode, first);
    const auto frame = ws.receive();
    if (!frame) return std::nullopt;
    EXPECT_EQ(frame->opcode, opcode) << "answered in the encoding of the first frame";
    const auto m = decoded(frame);
    if (!m || !std::holds_alternative<Refusal>(*m)) return std::nullopt;
    const auto close = ws.receive();
    EXPECT_TRUE(close && close->opcode == Opcode::close);
    EXPECT_EQ(close ? close->close_code() : 0, 1008) << "policy violation";
    EXPECT_TRUE(ws.wait_closed());
    return std::get<Refusal>(*m);
  };

  const auto garbage = refusal_of(Opcode::binary, "\xdd\xff\xff\xff\xff");
  ASSERT_TRUE(garbage.has_value());
  EXPECT_EQ(garbage->code, RefusalCode::malformed);
  EXPECT_EQ(garbage->reason,
            "the first message is broken: byte 0: a list announces 4294967295 elements but only 0 bytes remain");

  const auto command = refusal_of(Opcode::text, encode(Pause{5, {}}, Encoding::json));
  ASSERT_TRUE(command.has_value());
  EXPECT_EQ(command->code, RefusalCode::not_hello);
  EXPECT_EQ(command->reason, "the first message must be hello, not pause");

  const auto version =
      refusal_of(Opcode::binary, encode(Hello{99, kOperatorToken, "old", Encoding::msgpack}, Encoding::msgpack));
  ASSERT_TRUE(version.has_value());
  EXPECT_EQ(version->code, RefusalCode::version);
  EXPECT_EQ(version->reason, "protocol version 99 is not spoken here; this robot speaks version 2");
  const auto first_version =
      refusal_of(Opcode::binary, encode(Hello{1, kOperatorToken, "old", Encoding::msgpack}, Encoding::msgpack));
  ASSERT_TRUE(first_version.has_value());
  EXPECT_EQ(first_version->code, RefusalCode::version) << "version 1 reads no refusal codes";

  const auto no_token = refusal_of(
      Opcode::binary, encode(Hello{protocol_version, "", "anonymous", Encoding::msgpack}, Encoding::msgpack));
  ASSERT_TRUE(no_token.has_value());
  EXPECT_EQ(no_token->code, RefusalCode::token);
  EXPECT_EQ(no_token->reason, "no token given");

  EXPECT_EQ(server.stats().handshakes_refused, 5u);
  EXPECT_EQ(server_probe.opened.total(), 0u);
}

TEST(WebSocket, ADuplicateCommandIsAppliedOnceAndAnsweredAlike) {
  ServerProbe server_probe;
  WebSocketServer server(testing::server_options(), server_probe.callbacks());
  RawWebSocket ws(server.port());
  const auto welcome = greet(ws, Hello{protocol_version, kOperatorToken, "raw", Encoding::msgpack}, Encoding::msgpack);
  ASSERT_TRUE(welcome && std::holds_alternative<Welcome>(*welcome));

  const std::string force = encode(Force{77, {"done", "/patrol/go"}}, Encoding::msgpack);
  ws.send_binary(force);
  ws.send_binary(force);  // before the robot answered: it is being applied
  const auto first = server_probe.messages.pop();
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->second, Message(Force{77, {"done", "/patrol/go"}}));
  ASSERT_TRUE(eventually([&] { return server.stats().duplicates_dropped == 1; }));

  const auto feedback = CommandFeedback::refuse(77, FeedbackCode::rejected, "/patrol/go has no outcome \"done\"");
  server.send(first->first.id, feedback);
  EXPECT_EQ(decoded(ws.receive()), Message(feedback));

  ws.send_binary(force);  // after: the same feedback again, and nothing applied
  EXPECT_EQ(decoded(ws.receive()), Message(feedback));
  EXPECT_EQ(server.stats().duplicates_answered, 1u);

  ws.send_binary(encode(Force{78, {"done", "/patrol/go"}}, Encoding::msgpack));
  const auto next = server_probe.messages.pop();
  ASSERT_TRUE(next.has_value());
  EXPECT_EQ(command_id_of(next->second), 78u);
  EXPECT_EQ(server_probe.messages.total(), 2u) << "77 was applied once";
}

TEST(WebSocket, MalformedMessagesInASessionGetFeedbackWithoutAnId) {
  ServerProbe server_probe;
  WebSocketServer server(testing::server_options(), server_probe.callbacks());
  RawWebSocket ws(server.port());
  ASSERT_TRUE(greet(ws, Hello{protocol_version, kOperatorToken, "raw", Encoding::json}, Encoding::json));
  ws.send_text(R"({"type": "force", "id": 4, "outcome": 3})");
  const auto answer = decoded(ws.receive());
  ASSERT_TRUE(answer.has_value());
  const auto& feedback = std::get<CommandFeedback>(*answer);
  EXPECT_EQ(feedback.command, 0u);
  EXPECT_EQ(feedback.reason, "malformed message: force.outcome: expected a text, got an integer");
  ws.send_text(encode(Heartbeat{}, Encoding::json));
  const auto robot_only = decoded(ws.receive());
  ASSERT_TRUE(robot_only.has_value());
  EXPECT_EQ(std::get<CommandFeedback>(*robot_only).reason, "\"heartbeat\" is sent by robots, not by operators");
  EXPECT_EQ(server.stats().malformed, 1u);
  EXPECT_EQ(server_probe.messages.total(), 0u);
}

TEST(WebSocket, TheClientSendsAgainAfterAReconnectAndTheRobotAppliesOnce) {
  ServerProbe server_probe;
  WebSocketServer server(testing::server_options(), server_probe.callbacks());
  ClientProbe probe;
  auto options = testing::client_options(server.port(), kOperatorToken);
  options.retransmit_after = 100ms;
  WebSocketClient client(options, probe.callbacks());
  client.start();
  ASSERT_TRUE(probe.connected.pop().has_value());

  std::atomic<int> answers{0};
  const CommandId id = client.send(SetAutonomy{0, {Autonomy::full}}, [&](const CommandFeedback& f) {
    EXPECT_TRUE(f.accepted);
    ++answers;
  });
  const auto received = server_probe.messages.pop();
  ASSERT_TRUE(received.has_value());
  // The robot applies it, but the connection breaks before the feedback goes out.
  server.close(received->first.id, "maintenance");
  ASSERT_TRUE(probe.disconnected.pop().has_value());
  ASSERT_TRUE(probe.connected.pop().has_value()) << "reconnected";
  server.send(received->first.id, CommandFeedback::accept(id));  // to the old session: lost, but remembered

  ASSERT_TRUE(eventually([&] { return answers == 1; }));
  EXPECT_EQ(client.outstanding(), 0u);
  EXPECT_GE(client.stats().retransmissions, 1u);
  EXPECT_EQ(server_probe.messages.total(), 1u) << "applied once";
  EXPECT_GE(server.stats().duplicates_answered + server.stats().duplicates_dropped, 1u);
  std::this_thread::sleep_for(300ms);  // more copies of the feedback may come; none reaches the handler
  EXPECT_EQ(answers, 1);
}

TEST(WebSocket, ASessionThatDoesNotReadIsClosedAndSendNeverWaits) {
  ServerProbe server_probe;
  auto options = testing::server_options();
  options.max_queue_bytes = 256 * 1024;
  WebSocketServer server(options, server_probe.callbacks());
  RawWebSocket lazy(server.port());
  ASSERT_TRUE(greet(lazy, Hello{protocol_version, kObserverToken, "lazy", Encoding::msgpack}, Encoding::msgpack));
  ASSERT_TRUE(server_probe.opened.pop().has_value());
  const std::string text(1024, 'x');
  for (int i = 0; i < 40000; ++i) server.broadcast(LogLine{Severity::info, 1, text});  // 40 MB, never read
  const auto closed = server_probe.closed.pop();
  ASSERT_TRUE(closed.has_value());
  EXPECT_NE(closed->second.find("send queue overflow"), std::string::npos) << closed->second;
  EXPECT_EQ(server.stats().overflows, 1u);
  EXPECT_TRUE(server.sessions().empty());
}

TEST(WebSocket, SendIsSafeFromManyThreadsAndKeepsEachThreadsOrder) {
  ServerProbe server_probe;
  WebSocketServer server(testing::server_options(), server_probe.callbacks());
  ClientProbe probe;
  WebSocketClient client(testing::client_options(server.port(), kObserverToken), probe.callbacks());
  client.start();
  ASSERT_TRUE(probe.connected.pop().has_value());
  ASSERT_TRUE(eventually([&] { return server.sessions().size() == 1; }));
  constexpr int kThreads = 4;
  constexpr int kEach = 500;
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < kEach; ++i)
        server.broadcast(Transition{static_cast<StateId>(t), static_cast<std::uint16_t>(i)});
    });
  }
  for (auto& t : threads) t.join();
  std::array<int, kThreads> next{};
  for (int n = 0; n < kThreads * kEach; ++n) {
    const auto t = probe.next<Transition>();
    ASSERT_TRUE(t.has_value()) << n;
    ASSERT_LT(t->state, static_cast<StateId>(kThreads));
    EXPECT_EQ(t->outcome, next[t->state]++) << "thread " << t->state;
  }
}

TEST(WebSocket, ASessionFromWhichNothingIsHeardIsClosed) {
  ServerProbe server_probe;
  auto options = testing::server_options();
  options.idle_timeout = 300ms;  // pings at half of it; a client that answers none is gone
  WebSocketServer server(options, server_probe.callbacks());
  RawWebSocket mute(server.port());
  ASSERT_TRUE(greet(mute, Hello{protocol_version, kOperatorToken, "mute", Encoding::msgpack}, Encoding::msgpack));
  const auto closed = server_probe.closed.pop();
  ASSERT_TRUE(closed.has_value());
  EXPECT_EQ(closed->first.user, "Bob");
  EXPECT_EQ(closed->second, "nothing heard from the client in time");

  ClientProbe probe;  // a real client answers the pings and stays
  WebSocketClient client(testing::client_options(server.port(), kOperatorToken), probe.callbacks());
  client.start();
  ASSERT_TRUE(probe.connected.pop().has_value());
  std::this_thread::sleep_for(1s);
  EXPECT_TRUE(client.connected());
  EXPECT_EQ(server_probe.closed.total(), 1u);
}

TEST(WebSocket, TheRobotAcceptsAsManySessionsAsConfigured) {
  ServerProbe server_probe;
  auto options = testing::server_options();
  options.max_sessions = 1;
  WebSocketServer server(options, server_probe.callbacks());
  ClientProbe first_probe;
  WebSocketClient first(testing::client_options(server.port(), kOperatorToken), first_probe.callbacks());
  first.start();
  ASSERT_TRUE(first_probe.connected.pop().has_value());
  RawWebSocket second(server.port());
  const auto answer = greet(second, Hello{protocol_version, kObserverToken, "second", Encoding::json}, Encoding::json);
  ASSERT_TRUE(answer.has_value());
  ASSERT_TRUE(std::holds_alternative<Refusal>(*answer));
  EXPECT_EQ(std::get<Refusal>(*answer).code, RefusalCode::busy);
  EXPECT_FALSE(is_permanent(RefusalCode::busy)) << "a client may try again later";
}

TEST(WebSocket, StoppingTheServerDisconnectsTheClients) {
  ClientProbe probe;
  auto server_probe = std::make_unique<ServerProbe>();
  auto server = std::make_unique<WebSocketServer>(testing::server_options(), server_probe->callbacks());
  WebSocketClient client(testing::client_options(server->port(), kOperatorToken), probe.callbacks());
  client.start();
  ASSERT_TRUE(probe.connected.pop().has_value());
  server->stop();
  server->stop();  // twice is harmless
  const auto reason = probe.disconnected.pop();
  ASSERT_TRUE(reason.has_value());
  EXPECT_FALSE(client.connected());
  server.reset();
  client.stop();
  EXPECT_EQ(server_probe->closed.total(), 0u) << "no callback after stop";
}

TEST(WebSocket, APortInUseIsAClearError) {
  ServerProbe probe;
  WebSocketServer first(testing::server_options(), probe.callbacks());
  auto options = testing::server_options();
  options.port = first.port();
  try {
    WebSocketServer second(options, {});
    FAIL() << "bound a port in use";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot bind 127.0.0.1:" + std::to_string(first.port())), std::string::npos)
        << e.what();
  }
  options.address = "not an address";
  EXPECT_THROW(WebSocketServer(options, {}), Error);
}

TEST(WebSocket, ClientsSendWhatTheyQueuedBeforeConnecting) {
  ServerProbe server_probe;
  WebSocketServer* server_ptr = nullptr;
  server_probe.on_message = [&](const SessionInfo& s, const Message& m) {
    server_ptr->send(s.id, CommandFeedback::accept(*command_id_of(m)));
  };
  WebSocketServer server(testing::server_options(), server_probe.callbacks());
  server_ptr = &server;
  ClientProbe probe;
  WebSocketClient client(testing::client_options(server.port(), kOperatorToken), probe.callbacks());
  client.start();
  std::atomic<int> answered{0};
  for (int i = 0; i < 10; ++i) client.send(Pause{}, [&](const CommandFeedback&) { ++answered; });
  EXPECT_TRUE(eventually([&] { return answered == 10; }));
  EXPECT_EQ(server_probe.messages.total(), 10u);
}

TEST(WebSocketUrl, Parses) {
  const auto url = parse_websocket_url("ws://robot.local:9870/link");
  ASSERT_TRUE(url.has_value());
  EXPECT_EQ(url->host, "robot.local");
  EXPECT_EQ(url->port, 9870);
  EXPECT_EQ(url->target, "/link");
  const auto plain = parse_websocket_url("ws://10.0.0.2");
  ASSERT_TRUE(plain.has_value());
  EXPECT_EQ(plain->port, 80);
  EXPECT_EQ(plain->target, "/");
  const auto v6 = parse_websocket_url("ws://[::1]:9870");
  ASSERT_TRUE(v6.has_value());
  EXPECT_EQ(v6->host, "::1");
  EXPECT_EQ(v6->port, 9870);
  EXPECT_FALSE(parse_websocket_url("http://robot:80").has_value());
  EXPECT_FALSE(parse_websocket_url("ws://robot:0").has_value());
  EXPECT_FALSE(parse_websocket_url("ws://robot:99999").has_value());
  EXPECT_FALSE(parse_websocket_url("ws://robot:12ab").has_value());
  EXPECT_FALSE(parse_websocket_url("ws://:80").has_value());
}

}  // namespace
}  // namespace tandem::link
