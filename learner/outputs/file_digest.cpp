#include "learner/outputs/file_digest.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "learner/outputs/crc32c.h"

namespace sam::learner {

FileDigest DigestFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("open('" + path + "') failed: " + std::strerror(errno));
  FileDigest digest;
  std::vector<char> chunk(1 << 20);
  while (in) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    const auto n = static_cast<std::size_t>(in.gcount());
    digest.crc32c = Crc32cExtend(digest.crc32c, chunk.data(), n);
    digest.bytes += n;
  }
  if (in.bad()) throw std::runtime_error("read('" + path + "') failed: " + std::strerror(errno));
  return digest;
}

}  // namespace sam::learner
