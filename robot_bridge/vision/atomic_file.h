// Writes a whole file under a temporary name, then renames it into place, so a reader never sees half.
#pragma once

#include <filesystem>
#include <string_view>

namespace sam::bridge {

// Throws std::runtime_error naming the path and the system's reason.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes);

}  // namespace sam::bridge
