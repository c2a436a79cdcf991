#include "server/files/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>
#include <system_error>

namespace sam::files {
namespace fs = std::filesystem;
namespace {

[[noreturn]] void ThrowErrno(const char* call, const fs::path& path) {
  throw std::runtime_error(std::string(call) + "('" + path.string() + "') failed: " + std::strerror(errno));
}

// Closes on scope exit.
class Fd {
 public:
  Fd(const fs::path& path, int flags, const char* call)
      : path_(path), fd_(::open(path.c_str(), flags | O_CLOEXEC, 0644)) {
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
  fs::path path_;
  int fd_;
};

void WriteAndSync(const fs::path& temporary, std::string_view bytes) {
  Fd fd(temporary, O_WRONLY | O_CREAT | O_TRUNC, "open");
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd.get(), bytes.data() + written, bytes.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      ThrowErrno("write", temporary);
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(fd.get()) != 0) ThrowErrno("fsync", temporary);
  fd.Close();
}

}  // namespace

void SyncPath(const fs::path& path) {
  Fd fd(path, O_RDONLY, "open");
  if (::fsync(fd.get()) != 0) ThrowErrno("fsync", path);
}

void WriteFileAtomically(const fs::path& path, std::string_view bytes) {
  const fs::path temporary = path.string() + ".tmp";
  try {
    WriteAndSync(temporary, bytes);
  } catch (...) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw;
  }
  std::error_code error;
  fs::rename(temporary, path, error);
  if (error) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw std::runtime_error("rename('" + temporary.string() + "', '" + path.string() +
                             "') failed: " + error.message());
  }
  const fs::path parent = path.parent_path();
  SyncPath(parent.empty() ? fs::path(".") : parent);
}

}  // namespace sam::files
