// TensorBoard event files: records TensorBoard reads, checked by their CRCs.
#include "learner/outputs/tensorboard_writer.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace sam::learner {
namespace {

TEST(TensorBoardWriter, WritesReadableRecords) {
  const auto dir = std::filesystem::temp_directory_path() / "sam_tb_test";
  std::filesystem::remove_all(dir);
  std::string path;
  {
    TensorBoardWriter writer(dir.string());
    writer.AddScalar("loss", 0.5, 10);
    writer.AddPngImage("output", {0x89, 'P', 'N', 'G'}, 2, 3, 3, 11);
    writer.Flush();
    path = writer.path();
  }
  EXPECT_NE(path.find("events.out.tfevents."), std::string::npos);
  const auto records = ReadTfRecords(path);
  ASSERT_EQ(records.size(), 3u);
  EXPECT_NE(records[0].find("brain.Event:2"), std::string::npos);
  // Scalar event: ... step (field 2, varint 10), summary value tag "loss", simple_value 0.5f.
  const std::string scalar = EncodeScalarEvent(0.0, 10, "loss", 0.5f);
  EXPECT_EQ(records[1].substr(9), scalar.substr(9));           // equal after the wall time
  EXPECT_EQ(static_cast<unsigned char>(scalar[0]), 0x09u);     // field 1, fixed64
  EXPECT_EQ(scalar.substr(9, 2), std::string("\x10\x0a", 2));  // field 2 varint 10
  EXPECT_NE(records[2].find("PNG"), std::string::npos);
  // A flipped byte is caught by the CRC.
  {
    std::fstream file(path, std::ios::in | std::ios::out | std::ios::binary);
    file.seekp(20);
    file.put('\x7f');
  }
  EXPECT_THROW(ReadTfRecords(path), std::runtime_error);
}

}  // namespace
}  // namespace sam::learner
