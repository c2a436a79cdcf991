// The CSV logs, and how a resumed run continues them.
#include "learner/outputs/metrics_log.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

namespace sam::learner {
namespace {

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
