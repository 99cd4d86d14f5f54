// Tokens and roles: where tokens come from, what each role may send, and why it may not.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "link/support/samples.hpp"
#include "tandem/core/error.hpp"
#include "tandem/link/auth.hpp"

namespace tandem::link {
namespace {

const std::string kSupervisor = "3f9a0c2e6b7d41e8a5c0f2d9e4b1a7c3";
const std::string kOperator = "b8e1d4c7a2f5093e6d1c8b4a7f2e5d90";
const std::string kObserver = "0c7d2e9f4a1b8c3d6e5f0a9b2c7d4e1f";

const std::string kFile =
    "# tokens of rescue-1\n"
    "\n" +
    kSupervisor + "  supervisor  Alice (behavior supervisor)\n" + kOperator + "\toperator Bob   # day shift\n" +
    kObserver + " observer\n";

[[nodiscard]] std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return {};
}

class TempFile {
public:
  explicit TempFile(const std::string& text, std::filesystem::perms perms = std::filesystem::perms::owner_read |
                                                                            std::filesystem::perms::owner_write)
      : path_(std::filesystem::temp_directory_path() /
              ("tandem-link-tokens-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "-" +
               ::testing::UnitTest::GetInstance()->current_test_info()->name())) {
    std::ofstream(path_) << text;
    std::filesystem::permissions(path_, perms);
  }
  ~TempFile() {
    std::error_code ignored;
    std::filesystem::remove(path_, ignored);
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

private:
  std::filesystem::path path_;
};

TEST(ConstantTimeEqual, ComparesWholeStrings) {
  EXPECT_TRUE(constant_time_equal("", ""));
  EXPECT_TRUE(constant_time_equal(kOperator, kOperator));
  EXPECT_FALSE(constant_time_equal(kOperator, kObserver));
  EXPECT_FALSE(constant_time_equal(kOperator, kOperator.substr(0, 31)));
  EXPECT_FALSE(constant_time_equal(kOperator + "x", kOperator));
  EXPECT_FALSE(constant_time_equal("", "a"));
  std::string last = kOperator;
  last.back() = 'x';
  EXPECT_FALSE(constant_time_equal(kOperator, last));
  EXPECT_FALSE(constant_time_equal(std::string("ab\0c", 4), std::string("ab\0d", 4)));
  EXPECT_FALSE(constant_time_equal(std::string("ab\0", 3), "ab")) << "a zero byte is no padding";
}

TEST(TokenStore, ParsesTokenRoleAndName) {
  const TokenStore store = TokenStore::parse(kFile);
  EXPECT_EQ(store.size(), 3u);
  EXPECT_EQ(store.authenticate(kSupervisor), (Grant{Role::supervisor, "Alice (behavior supervisor)"}));
  EXPECT_EQ(store.authenticate(kOperator), (Grant{Role::operator_, "Bob"}));
  EXPECT_EQ(store.authenticate(kObserver), (Grant{Role::observer, "observer"})) << "the role names a nameless token";
  EXPECT_FALSE(store.authenticate("").has_value());
  EXPECT_FALSE(store.authenticate(kOperator.substr(1)).has_value());
  EXPECT_FALSE(store.authenticate(kOperator + " ").has_value());
  EXPECT_FALSE(store.authenticate("supervisor").has_value());
}

TEST(TokenStore, MistakesNameTheLine) {
  EXPECT_EQ(error_of([] { (void)TokenStore::parse("short operator\n", "tokens.txt"); }),
            "tokens.txt line 1: a token needs at least 16 characters, this one has 5");
  EXPECT_EQ(error_of([] { (void)TokenStore::parse("# c\n" + kOperator + " admin\n", "tokens.txt"); }),
            "tokens.txt line 2: unknown role \"admin\" (observer, operator or supervisor)");
  EXPECT_EQ(error_of([] { (void)TokenStore::parse(kOperator + "\n", "tokens.txt"); }),
            "tokens.txt line 1: a token needs a role (observer, operator or supervisor)");
  EXPECT_EQ(error_of([] { (void)TokenStore::parse(kOperator + " operator\n" + kOperator + " observer", "t"); }),
            "t line 2: this token is given twice");
  EXPECT_EQ(error_of([] { (void)TokenStore::parse("0123456789abcdef\"x operator", "t"); }),
            "t line 1: a token may hold only letters, digits and . _ ~ + / = -");
}

TEST(TokenStore, LoadsAFileAndWarnsWhenOthersMayReadIt) {
  const TempFile private_file(kFile);
  const TokenStore store = TokenStore::load(private_file.path());
  EXPECT_EQ(store.size(), 3u);
  EXPECT_TRUE(store.warnings().empty());

  const TempFile open_file(kFile, std::filesystem::perms::owner_read | std::filesystem::perms::owner_write |
                                      std::filesystem::perms::others_read);
  const TokenStore readable = TokenStore::load(open_file.path());
  EXPECT_EQ(readable.size(), 3u);
  ASSERT_EQ(readable.warnings().size(), 1u);
  EXPECT_NE(readable.warnings()[0].find("chmod 600"), std::string::npos);

  const std::string missing = error_of([] { (void)TokenStore::load("/nonexistent/tokens"); });
  EXPECT_EQ(missing, "tokens file /nonexistent/tokens: cannot be read");
}

TEST(TokenStore, ReadsTheEnvironment) {
  const char* variable = "TANDEM_LINK_TEST_TOKENS";
  ::unsetenv(variable);
  EXPECT_FALSE(TokenStore::from_environment(variable).has_value());
  const std::string value = kOperator + " operator Bob; " + kObserver + " observer";
  ::setenv(variable, value.c_str(), 1);
  const auto store = TokenStore::from_environment(variable);
  ASSERT_TRUE(store.has_value());
  EXPECT_EQ(store->size(), 2u);
  EXPECT_EQ(store->authenticate(kOperator), (Grant{Role::operator_, "Bob"}));
  ::setenv(variable, "tooshort operator", 1);
  EXPECT_EQ(error_of([&] { (void)TokenStore::from_environment(variable); }),
            "environment variable TANDEM_LINK_TEST_TOKENS entry 1: a token needs at least 16 characters, this one "
            "has 8");
  ::unsetenv(variable);
}

TEST(ClientToken, FromAFileOrTheEnvironment) {
  const TempFile file("# my token\n  " + kOperator + "  \n" + kObserver + "\n");
  EXPECT_EQ(load_client_token(file.path()), kOperator);
  const TempFile empty("# nothing here\n\n");
  EXPECT_NE(error_of([&] { (void)load_client_token(empty.path()); }).find("holds no token"), std::string::npos);

  const char* variable = "TANDEM_LINK_TEST_TOKEN";
  ::unsetenv(variable);
  EXPECT_FALSE(client_token_from_environment(variable).has_value());
  ::setenv(variable, "", 1);
  EXPECT_FALSE(client_token_from_environment(variable).has_value());
  ::setenv(variable, kSupervisor.c_str(), 1);
  EXPECT_EQ(client_token_from_environment(variable), kSupervisor);
  ::unsetenv(variable);
}

TEST(Roles, WhoMaySendWhat) {
  const auto may = [](Role role, MessageType type) { return authorize(role, type).allowed; };
  for (const MessageType t :
       {MessageType::attach, MessageType::sync, MessageType::structure_request, MessageType::userdata_request}) {
    EXPECT_TRUE(may(Role::observer, t)) << name_of(t) << ": observers see everything";
  }
  for (const MessageType t :
       {MessageType::autonomy, MessageType::confirm, MessageType::force, MessageType::pause, MessageType::resume,
        MessageType::repeat, MessageType::preempt, MessageType::breakpoint, MessageType::input}) {
    EXPECT_FALSE(may(Role::observer, t)) << name_of(t);
    EXPECT_TRUE(may(Role::operator_, t)) << name_of(t);
    EXPECT_TRUE(may(Role::supervisor, t)) << name_of(t);
  }
  for (const MessageType t : {MessageType::start, MessageType::lock, MessageType::unlock, MessageType::switch_}) {
    EXPECT_FALSE(may(Role::observer, t)) << name_of(t);
    EXPECT_FALSE(may(Role::operator_, t)) << name_of(t);
    EXPECT_TRUE(may(Role::supervisor, t)) << name_of(t);
  }
  for (const MessageType t : all_message_types()) {
    if (from_operator(t) && t != MessageType::hello) {
      EXPECT_TRUE(required_role(t).has_value()) << name_of(t) << ": every command has a role";
      EXPECT_TRUE(may(Role::supervisor, t)) << name_of(t) << ": a supervisor may send every command";
    } else {
      EXPECT_FALSE(required_role(t).has_value()) << name_of(t);
      EXPECT_FALSE(may(Role::supervisor, t)) << name_of(t) << ": nobody sends it once connected";
    }
  }
}

TEST(Roles, RefusalsSayWhy) {
  EXPECT_EQ(authorize(Role::observer, Message(Pause{1, {}})).reason,
            "refused: an observer commands nothing; \"pause\" needs the operator role");
  EXPECT_EQ(authorize(Role::operator_, Message(Switch{})).reason,
            "refused: \"switch\" needs the supervisor role, this session has operator");
  EXPECT_EQ(authorize(Role::supervisor, Message(Transition{})).reason,
            "\"transition\" is sent by robots, not by operators");
  EXPECT_EQ(authorize(Role::supervisor, Message(Hello{})).reason,
            "hello is the first message only; this session is open already");
  const Permission ok = authorize(Role::operator_, Message(Force{1, {"done", ""}}));
  EXPECT_TRUE(static_cast<bool>(ok));
  EXPECT_TRUE(ok.reason.empty());
}

}  // namespace
}  // namespace tandem::link
