// Files that survive a crash: written whole through a temporary that does not stay, replacing
// the old bytes; digests of what is on disk; failures named by path.
#include "learner/outputs/durable_files.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "learner/outputs/crc32c.h"

namespace sam::learner {
namespace {

namespace fs = std::filesystem;

class DurableFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  static std::string Read(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }

  fs::path dir_ = fs::temp_directory_path() / ("sam_durable_files_" + std::to_string(::getpid()));
};

TEST_F(DurableFiles, AnAtomicWriteReplacesTheFileAndLeavesNoTemporary) {
  const fs::path path = dir_ / "state.json";
  WriteFileAtomically(path.string(), "first");
  EXPECT_EQ(Read(path), "first");
  const std::string binary("a\0b\xff", 4);
  WriteFileAtomically(path.string(), binary);
  EXPECT_EQ(Read(path), binary);
  WriteFileAtomically(path.string(), "");
  EXPECT_EQ(Read(path), "");
  int files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir_)) ++files;
  EXPECT_EQ(files, 1);
}

TEST_F(DurableFiles, AWriteIntoAMissingFolderIsRefusedNamingThePath) {
  const std::string path = (dir_ / "missing" / "state.json").string();
  try {
    WriteFileAtomically(path, "x");
    FAIL() << "a file was written into a missing folder";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find(path), std::string::npos) << error.what();
  }
  EXPECT_THROW(SyncPath((dir_ / "missing").string()), std::runtime_error);
  SyncPath(dir_.string());  // a folder that exists
}

TEST_F(DurableFiles, TheDigestIsTheSizeAndCrc32cOfTheBytesOnDisk) {
  const fs::path path = dir_ / "weights.pt";
  // More than one read chunk (1 MiB), so that the CRC is carried across chunks.
  std::string text;
  for (int k = 0; k < 3000000; ++k) text.push_back(static_cast<char>(k * 7));
  WriteFileAtomically(path.string(), text);
  const FileDigest digest = DigestFile(path.string());
  EXPECT_EQ(digest.bytes, text.size());
  EXPECT_EQ(digest.crc32c, Crc32c(text.data(), text.size()));
  WriteFileAtomically(path.string(), "123456789");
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
