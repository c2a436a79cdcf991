// Captures the default spdlog logger's lines for one test (restored when it goes out of scope).
#pragma once

#include <spdlog/sinks/ringbuffer_sink.h>
#include <spdlog/spdlog.h>

#include <memory>
#include <string>
#include <vector>

namespace sam::testing {

class CapturedLog {
 public:
  explicit CapturedLog(std::size_t max_lines = 100000)
      : sink_(std::make_shared<spdlog::sinks::ringbuffer_sink_mt>(max_lines)), previous_(spdlog::default_logger()) {
    spdlog::set_default_logger(std::make_shared<spdlog::logger>("captured", sink_));
    spdlog::set_level(spdlog::level::info);
  }
  ~CapturedLog() { spdlog::set_default_logger(previous_); }
  CapturedLog(const CapturedLog&) = delete;
  CapturedLog& operator=(const CapturedLog&) = delete;

  std::vector<std::string> lines() const { return sink_->last_formatted(); }
  int CountContaining(const std::string& text) const {
    int count = 0;
    for (const std::string& line : lines()) count += line.find(text) != std::string::npos;
    return count;
  }

 private:
  std::shared_ptr<spdlog::sinks::ringbuffer_sink_mt> sink_;
  std::shared_ptr<spdlog::logger> previous_;
};

}  // namespace sam::testing
