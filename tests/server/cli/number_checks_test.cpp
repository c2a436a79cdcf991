// FiniteRange: what CLI11's own range checks let through (nan, inf) is refused, with the range.
#include "server/cli/number_checks.h"

#include <gtest/gtest.h>

#include <string>

namespace sam::cli {
namespace {

// CLI11's error text for `value`, or "" when the flag accepts it.
std::string Refusal(const std::string& value) {
  CLI::App app{"test"};
  double seconds = 0;
  app.add_option("--seconds", seconds)->check(FiniteRange(0.0, 3600.0));
  try {
    app.parse(std::vector<std::string>{value, "--seconds"});  // CLI11 reads this vector from the back
    return "";
  } catch (const CLI::ParseError& error) {
    return error.what();
  }
}

TEST(FiniteRange, AcceptsFiniteNumbersInTheRangeIncludingItsEnds) {
  for (const char* good : {"0", "3600", "12.5", "1e3"}) EXPECT_EQ(Refusal(good), "") << good;
}

TEST(FiniteRange, RefusesNanInfinitiesOutOfRangeAndTextNamingTheRange) {
  for (const char* bad : {"nan", "NaN", "inf", "-inf", "1e300", "-0.5", "3600.001", "soon", ""}) {
    const std::string refusal = Refusal(bad);
    EXPECT_NE(refusal.find("[0, 3600]"), std::string::npos) << "'" << bad << "': " << refusal;
  }
}

TEST(FiniteRange, CliElevensOwnChecksLetNanThroughWhichIsWhyThisExists) {
  CLI::App app{"test"};
  double value = 0;
  app.add_option("--value", value)->check(CLI::Range(0.0, 1.0));
  EXPECT_NO_THROW(app.parse(std::vector<std::string>{"nan", "--value"}));
  EXPECT_TRUE(std::isnan(value));
}

}  // namespace
}  // namespace sam::cli
