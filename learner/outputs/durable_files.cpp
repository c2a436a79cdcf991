#include "learner/outputs/durable_files.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "learner/outputs/crc32c.h"

namespace sam::learner {
namespace fs = std::filesystem;
namespace {

[[noreturn]] void ThrowErrno(const std::string& call, const std::string& path) {
  throw std::runtime_error(call + "('" + path + "') failed: " + std::strerror(errno));
}

// Closes on scope exit.
class Fd {
 public:
  Fd(const std::string& path, int flags, const char* call) : path_(path), fd_(::open(path.c_str(), flags | O_CLOEXEC, 0644)) {
    if (fd_ < 0) ThrowErrno(call, path);
  }
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }
  void Close() {
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) ThrowErrno("close", path_);
  }

 private:
  std::string path_;
  int fd_;
};

}  // namespace

void SyncPath(const std::string& path) {
  Fd fd(path, O_RDONLY, "open");
  if (::fsync(fd.get()) != 0) ThrowErrno("fsync", path);
}

void WriteFileAtomically(const std::string& path, const std::string& text) {
  const std::string temp = path + ".tmp";
  {
    Fd fd(temp, O_WRONLY | O_CREAT | O_TRUNC, "open");
    std::size_t written = 0;
    while (written < text.size()) {
      const ssize_t n = ::write(fd.get(), text.data() + written, text.size() - written);
      if (n < 0) {
        if (errno == EINTR) continue;
        ThrowErrno("write", temp);
      }
      written += static_cast<std::size_t>(n);
    }
    if (::fsync(fd.get()) != 0) ThrowErrno("fsync", temp);
    fd.Close();
  }
  fs::rename(temp, path);
  const fs::path parent = fs::path(path).parent_path();
  SyncPath(parent.empty() ? std::string(".") : parent.string());
}

FileDigest DigestFile(const std::string& path) {
  Fd fd(path, O_RDONLY, "open");
  FileDigest digest;
  std::vector<char> chunk(1 << 20);
  while (true) {
    const ssize_t n = ::read(fd.get(), chunk.data(), chunk.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      ThrowErrno("read", path);
    }
    if (n == 0) break;
    digest.crc32c = Crc32cExtend(digest.crc32c, chunk.data(), static_cast<std::size_t>(n));
    digest.bytes += static_cast<std::uint64_t>(n);
  }
  return digest;
}

}  // namespace sam::learner
