#include "robot_bridge/robots/ini_file.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>

#include "robot_bridge/config/config_error.h"
#include "server/sim/text_values.h"

namespace sam::bridge {

namespace {

std::string Trim(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r");
  if (first == std::string::npos) return "";
  const auto last = text.find_last_not_of(" \t\r");
  return text.substr(first, last - first + 1);
}

std::string Lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return std::tolower(c); });
  return text;
}

}  // namespace

IniSections ParseIni(const std::string& text, const std::string& source_name) {
  IniSections sections;
  std::map<std::string, std::string>* section = nullptr;
  std::string* last_value = nullptr;
  std::istringstream lines(text);
  std::string line;
  int line_number = 0;
  while (std::getline(lines, line)) {
    ++line_number;
    const std::string trimmed = Trim(line);
    if (trimmed.empty() || trimmed[0] == '#' || trimmed[0] == ';') continue;
    const std::string where = source_name + " line " + std::to_string(line_number);
    if ((line[0] == ' ' || line[0] == '\t') && last_value != nullptr) {
      *last_value += "\n" + trimmed;
      continue;
    }
    if (trimmed.front() == '[') {
      if (trimmed.back() != ']')
        throw ConfigError(where + ": section header '" + sim::ExcerptForMessage(trimmed) + "' lacks its ']'");
      section = &sections[Trim(trimmed.substr(1, trimmed.size() - 2))];
      last_value = nullptr;
      continue;
    }
    const auto separator = trimmed.find_first_of("=:");
    if (separator == std::string::npos) {
      throw ConfigError(where + ": '" + sim::ExcerptForMessage(trimmed) + "' is neither [section] nor key = value");
    }
    if (section == nullptr)
      throw ConfigError(where + ": key '" + sim::ExcerptForMessage(trimmed) + "' comes before any [section]");
    last_value = &((*section)[Lower(Trim(trimmed.substr(0, separator)))] = Trim(trimmed.substr(separator + 1)));
  }
  return sections;
}

IniSections ReadIniFile(const std::filesystem::path& path) {
  std::ifstream file(path);
  if (!file) throw ConfigError("cannot read " + path.string() + ": no such file or no permission");
  std::ostringstream text;
  text << file.rdbuf();
  return ParseIni(text.str(), path.string());
}

}  // namespace sam::bridge
