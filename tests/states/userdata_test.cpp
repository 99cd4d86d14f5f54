// SetUserdata: a literal value written to a key.
#include <gtest/gtest.h>

#include "states_support.hpp"

using namespace tandem;
using namespace tandem::testing;

TEST(SetUserdata, WritesItsValueToTheRemappedKey) {
  const Value target = {{"x", 4.0}, {"y", -1.5}, {"label", "checkpoint 2"}};
  Single s("SetUserdata", {{"value", target}}, {}, {.remapping = {{"data", "target"}}});
  EXPECT_EQ(s.run_for(), BehaviorStatus::finished);
  EXPECT_EQ(s.behavior->outcome(), "done");
  ASSERT_NE(s.key("target"), nullptr);
  EXPECT_EQ(*s.key("target"), target);
}

TEST(SetUserdata, OverwritesAnExistingValue) {
  Single s("SetUserdata", {{"value", 3}}, {{"data", "old"}});
  EXPECT_EQ(s.run_for(), BehaviorStatus::finished);
  EXPECT_EQ(*s.key("data"), 3);
}

TEST(SetUserdata, ValueIsRequired) {
  EXPECT_THROW(Single("SetUserdata", {}), LogicError);
}
