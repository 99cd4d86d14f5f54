// Duplicate command ids: applied once, answered with the same feedback every time.

#include <gtest/gtest.h>

#include <thread>

#include "tandem/link/dedup.hpp"

namespace tandem::link {
namespace {

using Verdict = Deduplicator::Verdict;

TEST(Deduplicator, AppliesOnceAndRepeatsTheFeedback) {
  Deduplicator dedup;
  EXPECT_EQ(dedup.admit(7).verdict, Verdict::fresh);
  EXPECT_EQ(dedup.admit(7).verdict, Verdict::pending) << "a copy while the command is being applied";
  EXPECT_FALSE(dedup.feedback_of(7).has_value());
  const auto refused = CommandFeedback::refuse(7, FeedbackCode::rejected, "no such outcome");
  dedup.complete(refused);
  for (int copy = 0; copy < 3; ++copy) {
    const auto again = dedup.admit(7);
    EXPECT_EQ(again.verdict, Verdict::answered);
    ASSERT_TRUE(again.feedback.has_value());
    EXPECT_EQ(*again.feedback, refused) << "the same feedback, reason included";
  }
  EXPECT_EQ(dedup.admit(8).verdict, Verdict::fresh) << "another id is another command";
  EXPECT_EQ(dedup.size(), 2u);
}

TEST(Deduplicator, RemembersFeedbackOfCommandsItNeverAdmitted) {
  Deduplicator dedup;
  dedup.complete(CommandFeedback::accept(5));
  const auto a = dedup.admit(5);
  EXPECT_EQ(a.verdict, Verdict::answered);
  EXPECT_TRUE(a.feedback->accepted);
}

TEST(Deduplicator, ForgetsTheOldestFirst) {
  Deduplicator dedup(3);
  EXPECT_EQ(dedup.capacity(), 3u);
  for (CommandId id = 1; id <= 3; ++id) {
    ASSERT_EQ(dedup.admit(id).verdict, Verdict::fresh);
    dedup.complete(CommandFeedback::accept(id));
  }
  EXPECT_EQ(dedup.admit(4).verdict, Verdict::fresh);
  EXPECT_EQ(dedup.size(), 3u);
  EXPECT_FALSE(dedup.knows(1)) << "the oldest went";
  EXPECT_TRUE(dedup.knows(2));
  EXPECT_TRUE(dedup.knows(4));
  EXPECT_EQ(dedup.admit(2).verdict, Verdict::answered);
  EXPECT_EQ(dedup.admit(4).verdict, Verdict::pending);
}

TEST(Deduplicator, CompletingTwiceKeepsTheLatestFeedback) {
  Deduplicator dedup;
  (void)dedup.admit(1);
  dedup.complete(CommandFeedback::refuse(1, FeedbackCode::rejected, "first"));
  dedup.complete(CommandFeedback::refuse(1, FeedbackCode::rejected, "second"));
  EXPECT_EQ(dedup.feedback_of(1)->reason, "second");
  EXPECT_EQ(dedup.size(), 1u);
}

TEST(Deduplicator, ManyThreadsAdmitEachIdOnce) {
  Deduplicator dedup(100000);
  constexpr int kThreads = 4;
  constexpr CommandId kIds = 2000;
  std::array<std::vector<CommandId>, kThreads> fresh;
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (CommandId id = 1; id <= kIds; ++id) {
        if (dedup.admit(id).verdict == Verdict::fresh) {
          fresh[static_cast<std::size_t>(t)].push_back(id);
          dedup.complete(CommandFeedback::accept(id));
        }
      }
    });
  }
  for (auto& t : threads) t.join();
  std::vector<int> times(kIds + 1, 0);
  for (const auto& ids : fresh) {
    for (const CommandId id : ids) ++times[id];
  }
  for (CommandId id = 1; id <= kIds; ++id) ASSERT_EQ(times[id], 1) << id;
}

TEST(Deduplicator, VerdictNames) {
  EXPECT_EQ(to_string(Verdict::fresh), "fresh");
  EXPECT_EQ(to_string(Verdict::pending), "pending");
  EXPECT_EQ(to_string(Verdict::answered), "answered");
}

}  // namespace
}  // namespace tandem::link
