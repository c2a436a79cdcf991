// Files that must not be lost or seen half-written (checkpoints, run outputs, pictures, calibrations):
// written to a temporary name beside the target, fsynced, renamed into place, and the folder fsynced,
// so that after a crash or a power cut the path holds either the old bytes or the new ones.
#pragma once

#include <filesystem>
#include <string_view>

namespace sam::files {

// Writes `bytes` to `path` through `path`.tmp: write, fsync, rename, fsync of the folder. The
// temporary file is removed when a step fails. Throws std::runtime_error naming the call, the path
// and the system's reason.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes);

// fsync(2) of a file or a folder (opened read-only); throws std::runtime_error naming the path.
void SyncPath(const std::filesystem::path& path);

}  // namespace sam::files
