#include "server/sim/config_key_listing.h"

#include <algorithm>
#include <cassert>
#include <cstddef>

namespace sam::sim {
namespace {

std::string TypeText(const FieldSpec& spec) {
  std::string text(ValueTypeName(spec.type));
  if (spec.nullable) text += " or null";
  return text;
}

std::string MeaningText(const FieldSpec& spec) {
  std::string text = spec.doc;
  if (!spec.allowed.empty()) {
    text += text.empty() ? "one of: " : " (one of: ";
    for (std::size_t k = 0; k < spec.allowed.size(); ++k) text += (k ? ", " : "") + spec.allowed[k];
    if (!spec.doc.empty()) text += ")";
  }
  return text;
}

void AppendPadded(std::string& line, const std::string& cell, std::size_t width) {
  line += cell;
  line.append(width - cell.size() + 2, ' ');
}

}  // namespace

std::string FormatKeyListing(const std::vector<KeyListingRow>& rows) {
  std::size_t key_width = 3, type_width = 4, value_width = 5;
  for (const KeyListingRow& row : rows) {
    assert(row.spec != nullptr);
    key_width = std::max(key_width, row.spec->name.size());
    type_width = std::max(type_width, TypeText(*row.spec).size());
    value_width = std::max(value_width, row.value_text.size());
  }
  std::string text;
  const auto add_line = [&](const std::string& key, const std::string& type, const std::string& value,
                            const std::string& meaning) {
    std::string line;
    AppendPadded(line, key, key_width);
    AppendPadded(line, type, type_width);
    AppendPadded(line, value, value_width);
    line += meaning;
    while (!line.empty() && line.back() == ' ') line.pop_back();
    text += line + "\n";
  };
  add_line("key", "type", "value", "meaning");
  for (const KeyListingRow& row : rows) {
    add_line(row.spec->name, TypeText(*row.spec), row.value_text, MeaningText(*row.spec));
  }
  return text;
}

}  // namespace sam::sim
