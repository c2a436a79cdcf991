// Checks for floating-point flags. CLI11's Range, PositiveNumber and NonNegativeNumber compare
// with < and >, so "nan" passes all three and "inf" the last two; a duration built from either
// is undefined behaviour. FiniteRange refuses both and names the range it allows.
#pragma once

#include <CLI/CLI.hpp>

#include <cmath>
#include <sstream>
#include <string>

namespace sam::cli {

// A finite number in [min, max].
inline CLI::Validator FiniteRange(double min, double max) {
  std::ostringstream range;
  range << "[" << min << ", " << max << "]";
  const std::string allowed = range.str();
  return CLI::Validator(
      [min, max, allowed](std::string& input) -> std::string {
        double value = 0;
        if (!CLI::detail::lexical_cast(input, value) || !std::isfinite(value) || value < min || value > max) {
          return "'" + input + "' is not a finite number in " + allowed;
        }
        return std::string();
      },
      "FLOAT in " + allowed, "FiniteRange");
}

}  // namespace sam::cli
