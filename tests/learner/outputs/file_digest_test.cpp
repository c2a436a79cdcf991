// Digests of the bytes on disk (checkpoint manifests); failures named by path. The atomic write
// itself is tested with its module, tests/server/files/atomic_file_test.cpp.
#include "learner/outputs/file_digest.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "learner/outputs/crc32c.h"
#include "server/files/atomic_file.h"

namespace sam::learner {
namespace {

namespace fs = std::filesystem;

class FileDigestTest : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path dir_ = fs::temp_directory_path() / ("sam_file_digest_" + std::to_string(::getpid()));
};

TEST_F(FileDigestTest, TheDigestIsTheSizeAndCrc32cOfTheBytesOnDisk) {
  const fs::path path = dir_ / "weights.pt";
  // More than one read chunk (1 MiB), so that the CRC is carried across chunks.
  std::string text;
  for (int k = 0; k < 3000000; ++k) text.push_back(static_cast<char>(k * 7));
  files::WriteFileAtomically(path.string(), text);
  const FileDigest digest = DigestFile(path.string());
  EXPECT_EQ(digest.bytes, text.size());
  EXPECT_EQ(digest.crc32c, Crc32c(text.data(), text.size()));
  files::WriteFileAtomically(path.string(), "123456789");
  EXPECT_EQ(DigestFile(path.string()), (FileDigest{9, 0xE3069283u}));
  try {
    DigestFile((dir_ / "absent").string());
    FAIL() << "an absent file was digested";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("absent"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace sam::learner
