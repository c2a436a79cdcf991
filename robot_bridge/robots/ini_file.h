// A reader for the INI files Python's configparser writes (the Vector SDK's sdk_config.ini):
// [section] headers, "key = value" or "key: value" lines, '#' and ';' comment lines, indented
// continuation lines. Keys are lower-cased, as configparser does; section names are kept.
#pragma once

#include <filesystem>
#include <map>
#include <string>

namespace sam::bridge {

using IniSections = std::map<std::string, std::map<std::string, std::string>>;

// Throws ConfigError naming the line for a line that is none of the above, or a key
// before the first section.
IniSections ParseIni(const std::string& text, const std::string& source_name);
// Throws ConfigError naming the file when it cannot be read.
IniSections ReadIniFile(const std::filesystem::path& path);

}  // namespace sam::bridge
