// The key listing people read (`sam_learner --list-keys`): every key once, with its type, its
// current value, its allowed values and a meaning; columns aligned.
#include "server/sim/config_key_listing.h"

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "server/sim/config.h"

namespace sam::sim {
namespace {

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(ConfigKeyListing, EveryEnvironmentKeyHasALineWithItsValueAndMeaning) {
  const EnvConfig config = PresetConfig("LargeColumns");
  const std::vector<std::string> lines = Lines(FormatKeyListing(EnvConfigFields(), config));
  ASSERT_EQ(lines.size(), EnvConfigFields().size() + 1) << "a header and one line per key";
  EXPECT_EQ(lines[0].rfind("key ", 0), 0u) << lines[0];
  for (std::size_t k = 0; k < EnvConfigFields().size(); ++k) {
    const ConfigField<EnvConfig>& field = EnvConfigFields()[k];
    const std::string& line = lines[k + 1];
    EXPECT_EQ(line.rfind(field.spec.name + " ", 0), 0u) << "line " << k + 1 << ": " << line;
    EXPECT_FALSE(field.spec.doc.empty()) << field.spec.name << " has no meaning to print";
    EXPECT_NE(line.find(field.spec.doc), std::string::npos) << line;
    EXPECT_NE(line.find(" " + FormatValueText(field.get(config)) + " "), std::string::npos) << line;
  }
}

TEST(ConfigKeyListing, NullableKeysAndFixedValueSetsAreSpelledOut) {
  EnvConfig config = PresetConfig("SmallEmpty");
  config.fixed_step_size.reset();
  const std::string text = FormatKeyListing(EnvConfigFields(), config);
  std::string fixed_step, obstacles;
  for (const std::string& line : Lines(text)) {
    if (line.rfind("fixed_step_size ", 0) == 0) fixed_step = line;
    if (line.rfind("obstacle_config ", 0) == 0) obstacles = line;
  }
  EXPECT_NE(fixed_step.find("double or null"), std::string::npos) << fixed_step;
  EXPECT_NE(fixed_step.find(" null "), std::string::npos) << fixed_step;
  EXPECT_NE(obstacles.find("one of: small_empty, small_columns, large_columns, large_divider"), std::string::npos)
      << obstacles;
}

TEST(ConfigKeyListing, ColumnsStartAtTheSameOffsetOnEveryLine) {
  const FieldSpec short_key{"a", ValueType::kInt32, false, {}, "first"};
  const FieldSpec long_key{"a_much_longer_key", ValueType::kDouble, true, {}, "second"};
  const std::vector<std::string> lines = Lines(FormatKeyListing({{&short_key, "1"}, {&long_key, "0.25"}}));
  ASSERT_EQ(lines.size(), 3u);
  const std::size_t meaning_column = lines[0].find("meaning");
  ASSERT_NE(meaning_column, std::string::npos);
  EXPECT_EQ(lines[1].find("first"), meaning_column) << lines[1];
  EXPECT_EQ(lines[2].find("second"), meaning_column) << lines[2];
  EXPECT_EQ(lines[1].find("int32"), lines[0].find("type")) << lines[1];
  EXPECT_EQ(lines[2].find("0.25"), lines[0].find("value")) << lines[2];
}

}  // namespace
}  // namespace sam::sim
