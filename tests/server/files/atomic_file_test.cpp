// files::WriteFileAtomically on a real folder: the bytes land whole, an existing file is replaced,
// no temporary file is left behind, and a write that cannot happen throws naming the path.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "server/files/atomic_file.h"

namespace sam::testing {
namespace {

namespace fs = std::filesystem;

std::string ReadAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

class AtomicFile : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = fs::temp_directory_path() / ("sam_atomic_file_test_" + std::to_string(::getpid()));
    fs::remove_all(folder_);
    fs::create_directories(folder_);
  }
  void TearDown() override { fs::remove_all(folder_); }
  fs::path folder_;
};

TEST_F(AtomicFile, WritesTheBytesAndLeavesNoTemporaryFile) {
  const std::string bytes("binary\0bytes\n", 13);
  files::WriteFileAtomically(folder_ / "out.bin", bytes);
  EXPECT_EQ(ReadAll(folder_ / "out.bin"), bytes);
  EXPECT_FALSE(fs::exists(folder_ / "out.bin.tmp"));
  EXPECT_EQ(std::distance(fs::directory_iterator(folder_), fs::directory_iterator()), 1);
}

TEST_F(AtomicFile, ReplacesAnExistingFile) {
  files::WriteFileAtomically(folder_ / "eval.json", "{\"old\": true}\n");
  files::WriteFileAtomically(folder_ / "eval.json", "{}\n");
  EXPECT_EQ(ReadAll(folder_ / "eval.json"), "{}\n");
}

TEST_F(AtomicFile, AMissingFolderThrowsNamingThePath) {
  const fs::path path = folder_ / "no_such_folder" / "out.txt";
  try {
    files::WriteFileAtomically(path, "text");
    FAIL() << "writing into a missing folder succeeded";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find(path.string() + ".tmp"), std::string::npos) << error.what();
  }
}

TEST_F(AtomicFile, AFailedRenameRemovesTheTemporaryFileAndKeepsTheTarget) {
  // A folder that is not empty cannot be replaced by a file: the rename fails after the write.
  fs::create_directories(folder_ / "taken" / "inside");
  EXPECT_THROW(files::WriteFileAtomically(folder_ / "taken", "text"), std::runtime_error);
  EXPECT_FALSE(fs::exists(folder_ / "taken.tmp"));
  EXPECT_TRUE(fs::is_directory(folder_ / "taken" / "inside"));
}

}  // namespace
}  // namespace sam::testing
