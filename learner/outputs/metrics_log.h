// Append-only CSV tables of a run (episodes.csv, steps.csv). On resume, rows written after the
// checkpoint (first column = transitions so far) are dropped, so the table reads as one run.
#pragma once

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace sam::learner {

class CsvLog {
 public:
  // Opens `path` for appending; writes `columns` as the header when the file is new. With
  // `keep_rows_up_to` set, first drops rows whose first column is larger, and with
  // `keep_at_most_rows` set, every row after that many.
  CsvLog(const std::string& path, const std::vector<std::string>& columns, std::int64_t keep_rows_up_to = -1,
         std::int64_t keep_at_most_rows = -1);
  void Row(const std::vector<double>& values);  // one value per column
  void Flush() { out_.flush(); }

 private:
  std::size_t columns_;
  std::ofstream out_;
};

}  // namespace sam::learner
