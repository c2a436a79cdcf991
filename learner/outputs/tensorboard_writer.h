// Writes TensorBoard event files (events.out.tfevents.*): TFRecord framing (length, masked
// CRC-32C, payload, masked CRC-32C) around tensorflow.Event protos encoded by hand (scalars and
// PNG images), so TensorBoard shows a run without TensorFlow or protobuf generated code.
#pragma once

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace sam::learner {

class TensorBoardWriter {
 public:
  // Creates `directory` and a new event file in it. Throws std::runtime_error naming the path.
  explicit TensorBoardWriter(const std::string& directory);
  void AddScalar(const std::string& tag, double value, std::int64_t step);
  void AddPngImage(const std::string& tag, const std::vector<unsigned char>& png, int height, int width, int channels,
                   std::int64_t step);
  void Flush();
  const std::string& path() const { return path_; }

 private:
  void WriteRecord(const std::string& payload);
  std::string path_;
  std::ofstream out_;
};

// --- The encoding, exposed for tests and readers --------------------------------------------
std::string EncodeScalarEvent(double wall_time_s, std::int64_t step, const std::string& tag, float value);
std::string EncodeImageEvent(double wall_time_s, std::int64_t step, const std::string& tag,
                             const std::vector<unsigned char>& png, int height, int width, int channels);
std::string EncodeFileVersionEvent(double wall_time_s);
// Reads every record payload of an event file, checking both CRCs; throws on corruption.
std::vector<std::string> ReadTfRecords(const std::string& path);

}  // namespace sam::learner
