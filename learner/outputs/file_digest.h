// The size and CRC-32C of a file, read in chunks, to verify what was written durably (the files
// themselves are written with server/files/atomic_file.h).
#pragma once

#include <cstdint>
#include <string>

namespace sam::learner {

struct FileDigest {
  std::uint64_t bytes = 0;
  std::uint32_t crc32c = 0;
  bool operator==(const FileDigest&) const = default;
};
// Throws std::runtime_error naming the path when it cannot be read.
FileDigest DigestFile(const std::string& path);

}  // namespace sam::learner
