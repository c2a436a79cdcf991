#include "server/sim/text_values.h"

#include <gtest/gtest.h>

namespace sam::sim {
namespace {

TEST(TextValues, SplitKeyValueTextSplitsAtTheFirstEquals) {
  const std::optional<KeyValueText> plain = SplitKeyValueText("num_cubes=10");
  ASSERT_TRUE(plain.has_value());
  EXPECT_EQ(plain->key, "num_cubes");
  EXPECT_EQ(plain->value, "10");

  const std::optional<KeyValueText> nested = SplitKeyValueText("experiment_name=a=b");
  ASSERT_TRUE(nested.has_value());
  EXPECT_EQ(nested->key, "experiment_name");
  EXPECT_EQ(nested->value, "a=b");

  const std::optional<KeyValueText> empty_value = SplitKeyValueText("fixed_step_size=");
  ASSERT_TRUE(empty_value.has_value());
  EXPECT_EQ(empty_value->key, "fixed_step_size");
  EXPECT_EQ(empty_value->value, "");
}

TEST(TextValues, SplitKeyValueTextRefusesTextWithoutAKeyOrAnEquals) {
  EXPECT_FALSE(SplitKeyValueText("num_cubes").has_value());
  EXPECT_FALSE(SplitKeyValueText("=10").has_value());
  EXPECT_FALSE(SplitKeyValueText("").has_value());
}

}  // namespace
}  // namespace sam::sim
