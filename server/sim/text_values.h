// Parsing and printing of the scalar values of config files, gRPC maps and --set flags, shared by
// every config reader so that "0.25", "true" and "null" mean the same thing everywhere.
#pragma once

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sam::sim {

inline bool IsNullText(std::string_view text) {
  return text == "null" || text == "~" || text == "None" || text.empty();
}

// The spellings ParseBoolText accepts, true's then false's: YAML 1.2's core schema and 1/0.
// yes/no/on/off are not among them: YAML 1.1 reads them as booleans and YAML 1.2 as strings,
// so a file that used them would mean different things to different readers.
inline const std::vector<std::string>& BoolSpellings() {
  static const std::vector<std::string> spellings = {"true", "True", "TRUE", "1", "false", "False", "FALSE", "0"};
  return spellings;
}

inline std::optional<bool> ParseBoolText(std::string_view text) {
  const std::vector<std::string>& spellings = BoolSpellings();
  for (std::size_t i = 0; i < spellings.size(); ++i) {
    if (text == spellings[i]) return i < spellings.size() / 2;
  }
  return std::nullopt;
}

// A finite number, the whole text. Subnormal magnitudes (below about 2.2e-308) are refused:
// printed back they do not read as the same double with every parser (std::stod throws on
// them), so a value accepted here could not round-trip through a config file or the wire.
inline std::optional<double> ParseFiniteText(std::string_view text) {
  double value = 0.0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || !std::isfinite(value)) return std::nullopt;
  if (value != 0.0 && std::fpclassify(value) != FP_NORMAL) return std::nullopt;
  return value;
}

// An integer in range, also written as an integral float ("10.0", as YAML writers produce).
template <typename Int>
std::optional<Int> ParseIntegerText(std::string_view text) {
  Int value = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec == std::errc() && ptr == end) return value;
  if (ec == std::errc::result_out_of_range) return std::nullopt;
  const std::optional<double> as_double = ParseFiniteText(text);
  // The upper bound is exclusive: max() rounds up to 2^digits as a double, which does not fit.
  const double upper_exclusive = std::ldexp(1.0, std::numeric_limits<Int>::digits);
  if (as_double && std::floor(*as_double) == *as_double &&
      *as_double >= static_cast<double>(std::numeric_limits<Int>::min()) && *as_double < upper_exclusive) {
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

// A client's or a file's text as quoted in an error message: at most `max_chars` characters,
// then how long the whole was, so one oversized value cannot make an oversized message.
inline std::string ExcerptForMessage(std::string_view text, std::size_t max_chars = 200) {
  if (text.size() <= max_chars) return std::string(text);
  return std::string(text.substr(0, max_chars)) + "... (" + std::to_string(text.size()) + " bytes in all)";
}

// The name among `names` closest to `typed` by edit distance, when it is close enough to be
// the name meant (at most a third of its length away); empty otherwise. For "did you mean".
inline std::string ClosestName(std::string_view typed, const std::vector<std::string>& names) {
  if (typed.size() > 200) return "";
  std::string best;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (const std::string& name : names) {
    std::vector<std::size_t> row(name.size() + 1);
    for (std::size_t j = 0; j <= name.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= typed.size(); ++i) {
      std::size_t diagonal = row[0];
      row[0] = i;
      for (std::size_t j = 1; j <= name.size(); ++j) {
        const std::size_t above = row[j];
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (typed[i - 1] == name[j - 1] ? 0 : 1)});
        diagonal = above;
      }
    }
    if (row[name.size()] < best_distance) {
      best_distance = row[name.size()];
      best = name;
    }
  }
  return best_distance * 3 <= std::max(typed.size(), best.size()) ? best : "";
}

// " (did you mean 'x'?)" or "".
inline std::string DidYouMean(std::string_view typed, const std::vector<std::string>& names) {
  const std::string closest = ClosestName(typed, names);
  return closest.empty() ? "" : " (did you mean '" + closest + "'?)";
}

inline std::string JoinNames(const std::vector<std::string>& names) {
  std::string joined;
  for (const auto& name : names) joined += (joined.empty() ? "" : ", ") + name;
  return joined;
}

// A --set flag's "key=value", split at its first '=' (the value may hold more of them, or none);
// nullopt when there is no '=' or no key before it. The one split of every tool's --set.
struct KeyValueText {
  std::string key;
  std::string value;
};

inline std::optional<KeyValueText> SplitKeyValueText(std::string_view text) {
  const std::size_t equals = text.find('=');
  if (equals == std::string_view::npos || equals == 0) return std::nullopt;
  return KeyValueText{std::string(text.substr(0, equals)), std::string(text.substr(equals + 1))};
}

}  // namespace sam::sim
