// Exploration schedule, CRC-32C, TensorBoard records and the CSV log.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "learner/outputs/crc32c.h"
#include "learner/config/epsilon_schedule.h"
#include "learner/outputs/metrics_log.h"
#include "learner/outputs/tensorboard_writer.h"

namespace sam::learner {
namespace {

TEST(ExplorationEpsilon, PaperScheduleAtKnownSteps) {
  // 1000 random steps, then 1.0 -> 0.01 linearly over 6000 transitions.
  EXPECT_DOUBLE_EQ(ExplorationEpsilon(0, 1000, 6000, 0.01), 1.0);
  EXPECT_DOUBLE_EQ(ExplorationEpsilon(1000, 1000, 6000, 0.01), 1.0);
  EXPECT_DOUBLE_EQ(ExplorationEpsilon(4000, 1000, 6000, 0.01), 1.0 - 0.5 * 0.99);
  EXPECT_NEAR(ExplorationEpsilon(7000, 1000, 6000, 0.01), 0.01, 1e-12);
  EXPECT_NEAR(ExplorationEpsilon(60000, 1000, 6000, 0.01), 0.01, 1e-12);
  EXPECT_NEAR(ExplorationEpsilon(1600, 1000, 6000, 0.01), 1.0 - 0.1 * 0.99, 1e-12);
  EXPECT_DOUBLE_EQ(ExplorationEpsilon(5, 0, 0, 0.05), 0.05);
}

TEST(Crc32c, KnownVectors) {
  EXPECT_EQ(Crc32c("123456789", 9), 0xE3069283u);
  EXPECT_EQ(Crc32c("", 0), 0u);
  const std::uint32_t crc = Crc32c("123456789", 9);
  EXPECT_EQ(MaskedCrc32c("123456789", 9), ((crc >> 15) | (crc << 17)) + 0xa282ead8u);
}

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
  EXPECT_EQ(records[1].substr(9), scalar.substr(9));  // equal after the wall time
  EXPECT_EQ(static_cast<unsigned char>(scalar[0]), 0x09u);  // field 1, fixed64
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

TEST(CsvLog, DropsRowsAfterTheCheckpointOnResume) {
  const auto path = (std::filesystem::temp_directory_path() / "sam_csv_test.csv").string();
  std::filesystem::remove(path);
  {
    CsvLog log(path, {"timestep", "value"});
    for (int t = 10; t <= 50; t += 10) log.Row({static_cast<double>(t), t * 0.5});
  }
  {
    CsvLog log(path, {"timestep", "value"}, 30);
    log.Row({40.0, 99.0});
  }
  std::ifstream in(path);
  std::string all((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(all, "timestep,value\n10,5\n20,10\n30,15\n40,99\n");
}

}  // namespace
}  // namespace sam::learner
