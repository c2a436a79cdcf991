// A config table printed for people (`sam_learner --list-keys`): every key with its type, the
// value it has now, the values it allows and what it means, from the same rows that read it.
#pragma once

#include <string>
#include <vector>

#include "server/sim/config_field.h"
#include "server/sim/config_value.h"

namespace sam::sim {

struct KeyListingRow {
  const FieldSpec* spec = nullptr;
  std::string value_text;  // FormatValueText of the key's current value
};

// One line per row, columns aligned: key, type ("double or null" for nullable keys), value,
// meaning (with "one of: ..." for strings with a fixed set of values).
std::string FormatKeyListing(const std::vector<KeyListingRow>& rows);

template <typename Config>
std::string FormatKeyListing(const std::vector<ConfigField<Config>>& fields, const Config& config) {
  std::vector<KeyListingRow> rows;
  rows.reserve(fields.size());
  for (const ConfigField<Config>& field : fields) rows.push_back({&field.spec, FormatValueText(field.get(config))});
  return FormatKeyListing(rows);
}

}  // namespace sam::sim
