// Files that must survive a crash: written to a temporary name, fsynced, renamed into place,
// and their folder fsynced, so that after a power cut a path holds either the old bytes or the
// new ones. And the size and CRC-32C of a file, read in chunks, to verify what was written.
#pragma once

#include <cstdint>
#include <string>

namespace sam::learner {

// Writes `text` to `path` through `path`.tmp: write, fsync, rename, fsync of the folder.
// Throws std::runtime_error naming the path and errno's text.
void WriteFileAtomically(const std::string& path, const std::string& text);

// fsync(2) of a file or a folder (opened read-only); throws std::runtime_error naming the path.
void SyncPath(const std::string& path);

struct FileDigest {
  std::uint64_t bytes = 0;
  std::uint32_t crc32c = 0;
  bool operator==(const FileDigest&) const = default;
};
// Throws std::runtime_error naming the path when it cannot be read.
FileDigest DigestFile(const std::string& path);

}  // namespace sam::learner
