// Config values worth round-tripping, and bit-exact comparison, shared by the tests of every
// form a config takes (text and JSON here, the wire in tests/server, the learner's files).
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "server/sim/config_value.h"

namespace sam::sim::testing {

// Doubles that a decimal round trip with too few digits, or through float, would change.
inline std::vector<double> HardDoubles() {
  return {0.1,
          1e-300,
          std::nextafter(0.1, 1.0),
          std::nextafter(1.0, 0.0),
          std::numeric_limits<double>::min(),  // the smallest normal magnitude
          -0.0,
          std::numeric_limits<double>::max(),
          -123456.789e-7};
}

// Every value of `spec`'s type worth trying: the hard doubles, the integer limits, each
// allowed string, and null for a nullable key (last).
inline std::vector<ConfigValue> SampleValues(const FieldSpec& spec) {
  std::vector<ConfigValue> values;
  switch (spec.type) {
    case ValueType::kBool: values = {true, false}; break;
    case ValueType::kInt32:
      values = {std::numeric_limits<std::int32_t>::min(), std::int32_t{0}, std::numeric_limits<std::int32_t>::max()};
      break;
    case ValueType::kUInt64: values = {std::uint64_t{0}, std::numeric_limits<std::uint64_t>::max()}; break;
    case ValueType::kDouble:
      for (double d : HardDoubles()) values.emplace_back(d);
      break;
    case ValueType::kString:
      for (const auto& name : spec.allowed) values.emplace_back(name);
      break;
  }
  if (spec.nullable) values.emplace_back(std::monostate{});
  return values;
}

// Same alternative and the same bits (so -0.0 differs from 0.0).
inline bool BitIdentical(const ConfigValue& a, const ConfigValue& b) {
  if (a.index() != b.index()) return false;
  if (const double* x = std::get_if<double>(&a)) {
    const double y = std::get<double>(b);
    return std::memcmp(x, &y, sizeof(double)) == 0;
  }
  return a == b;
}

}  // namespace sam::sim::testing
