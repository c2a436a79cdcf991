// Parsing and printing of the scalar values of config files, gRPC maps and --set flags, shared by
// every config reader so that "0.25", "true" and "null" mean the same thing everywhere.
#pragma once

#include <charconv>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sam::sim {

inline bool IsNullText(std::string_view text) { return text == "null" || text == "~" || text == "None" || text.empty(); }

inline std::optional<bool> ParseBoolText(std::string_view text) {
  if (text == "true" || text == "True") return true;
  if (text == "false" || text == "False") return false;
  return std::nullopt;
}

// A finite number, the whole text.
inline std::optional<double> ParseFiniteText(std::string_view text) {
  double value = 0.0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || !std::isfinite(value)) return std::nullopt;
  return value;
}

// An integer in range, also written as an integral float ("10.0", as YAML writers produce).
template <typename Int>
std::optional<Int> ParseIntegerText(std::string_view text) {
  Int value = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec == std::errc() && ptr == end) return value;
  const std::optional<double> as_double = ParseFiniteText(text);
  if (as_double && std::floor(*as_double) == *as_double && *as_double >= static_cast<double>(std::numeric_limits<Int>::min()) &&
      *as_double <= static_cast<double>(std::numeric_limits<Int>::max())) {
    return static_cast<Int>(*as_double);
  }
  return std::nullopt;
}

// The shortest text that reads back as the same double.
inline std::string FormatDoubleText(double value) {
  char text[32];
  const auto result = std::to_chars(text, text + sizeof(text), value);
  return std::string(text, result.ptr);
}

inline std::string JoinNames(const std::vector<std::string>& names) {
  std::string joined;
  for (const auto& name : names) joined += (joined.empty() ? "" : ", ") + name;
  return joined;
}

}  // namespace sam::sim
