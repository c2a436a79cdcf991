#include "learner/outputs/metrics_log.h"

#include <cassert>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "server/files/atomic_file.h"

namespace sam::learner {

CsvLog::CsvLog(const std::string& path, const std::vector<std::string>& columns, std::int64_t keep_rows_up_to,
               std::int64_t keep_at_most_rows)
    : columns_(columns.size()) {
  const bool exists = std::filesystem::exists(path);
  if (exists && keep_rows_up_to >= 0) {
    std::ifstream in(path);
    std::string line, kept;
    bool header = true;
    std::int64_t rows = 0;
    while (std::getline(in, line)) {
      if (header) {
        kept += line + "\n";
        header = false;
        continue;
      }
      if (line.empty() || std::stod(line.substr(0, line.find(','))) > keep_rows_up_to) continue;
      if (keep_at_most_rows >= 0 && rows >= keep_at_most_rows) continue;
      kept += line + "\n";
      ++rows;
    }
    files::WriteFileAtomically(path, kept);
  }
  out_.open(path, std::ios::app);
  if (!out_) throw std::runtime_error("cannot write '" + path + "'");
  if (!exists) {
    for (std::size_t i = 0; i < columns.size(); ++i) out_ << (i ? "," : "") << columns[i];
    out_ << "\n";
  }
}

void CsvLog::Row(const std::vector<double>& values) {
  assert(values.size() == columns_);
  std::ostringstream line;
  line.precision(9);
  for (std::size_t i = 0; i < values.size(); ++i) line << (i ? "," : "") << values[i];
  out_ << line.str() << "\n";
}

}  // namespace sam::learner
