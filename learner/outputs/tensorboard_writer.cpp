#include "learner/outputs/tensorboard_writer.h"

#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "learner/outputs/crc32c.h"

namespace sam::learner {
namespace {

// Protobuf wire format: varints, fixed64 doubles, fixed32 floats, length-delimited fields.
void Varint(std::string& out, std::uint64_t value) {
  while (value >= 0x80) {
    out.push_back(static_cast<char>((value & 0x7F) | 0x80));
    value >>= 7;
  }
  out.push_back(static_cast<char>(value));
}
void Tag(std::string& out, int field, int wire_type) {
  Varint(out, (static_cast<std::uint64_t>(field) << 3) | wire_type);
}
void Bytes(std::string& out, int field, const void* data, std::size_t size) {
  Tag(out, field, 2);
  Varint(out, size);
  out.append(static_cast<const char*>(data), size);
}
void String(std::string& out, int field, const std::string& text) { Bytes(out, field, text.data(), text.size()); }
void Double(std::string& out, int field, double value) {
  Tag(out, field, 1);
  char bytes[8];
  std::memcpy(bytes, &value, 8);
  out.append(bytes, 8);
}
void Float(std::string& out, int field, float value) {
  Tag(out, field, 5);
  char bytes[4];
  std::memcpy(bytes, &value, 4);
  out.append(bytes, 4);
}
void Int(std::string& out, int field, std::int64_t value) {
  Tag(out, field, 0);
  Varint(out, static_cast<std::uint64_t>(value));
}

// Event { double wall_time = 1; int64 step = 2; string file_version = 3; Summary summary = 5; }
// Summary { repeated Value value = 1; }  Value { string tag = 1; float simple_value = 2; Image image = 4; }
// Image { int32 height = 1; int32 width = 2; int32 colorspace = 3; bytes encoded_image_string = 4; }
std::string EventWithSummaryValue(double wall_time_s, std::int64_t step, const std::string& value) {
  std::string summary;
  Bytes(summary, 1, value.data(), value.size());
  std::string event;
  Double(event, 1, wall_time_s);
  Int(event, 2, step);
  Bytes(event, 5, summary.data(), summary.size());
  return event;
}

double WallTimeNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

template <typename T>
void AppendLittleEndian(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}

}  // namespace

std::string EncodeScalarEvent(double wall_time_s, std::int64_t step, const std::string& tag, float value) {
  std::string v;
  String(v, 1, tag);
  Float(v, 2, value);
  return EventWithSummaryValue(wall_time_s, step, v);
}

std::string EncodeImageEvent(double wall_time_s, std::int64_t step, const std::string& tag,
                             const std::vector<unsigned char>& png, int height, int width, int channels) {
  std::string image;
  Int(image, 1, height);
  Int(image, 2, width);
  Int(image, 3, channels);
  Bytes(image, 4, png.data(), png.size());
  std::string v;
  String(v, 1, tag);
  Bytes(v, 4, image.data(), image.size());
  return EventWithSummaryValue(wall_time_s, step, v);
}

std::string EncodeFileVersionEvent(double wall_time_s) {
  std::string event;
  Double(event, 1, wall_time_s);
  String(event, 3, "brain.Event:2");
  return event;
}

TensorBoardWriter::TensorBoardWriter(const std::string& directory) {
  std::filesystem::create_directories(directory);
  char host[256] = "localhost";
  gethostname(host, sizeof(host) - 1);
  const double now = WallTimeNow();
  path_ = (std::filesystem::path(directory) / ("events.out.tfevents." + std::to_string(static_cast<std::int64_t>(now)) +
                                               "." + host + "." + std::to_string(getpid())))
              .string();
  out_.open(path_, std::ios::binary | std::ios::app);
  if (!out_) throw std::runtime_error("cannot create TensorBoard event file '" + path_ + "'");
  WriteRecord(EncodeFileVersionEvent(now));
  Flush();
}

void TensorBoardWriter::AddScalar(const std::string& tag, double value, std::int64_t step) {
  WriteRecord(EncodeScalarEvent(WallTimeNow(), step, tag, static_cast<float>(value)));
}

void TensorBoardWriter::AddPngImage(const std::string& tag, const std::vector<unsigned char>& png, int height,
                                    int width, int channels, std::int64_t step) {
  WriteRecord(EncodeImageEvent(WallTimeNow(), step, tag, png, height, width, channels));
}

void TensorBoardWriter::Flush() { out_.flush(); }

void TensorBoardWriter::WriteRecord(const std::string& payload) {
  std::string header;
  AppendLittleEndian<std::uint64_t>(header, payload.size());
  std::string record = header;
  AppendLittleEndian<std::uint32_t>(record, MaskedCrc32c(header.data(), header.size()));
  record += payload;
  AppendLittleEndian<std::uint32_t>(record, MaskedCrc32c(payload.data(), payload.size()));
  out_.write(record.data(), static_cast<std::streamsize>(record.size()));
}

std::vector<std::string> ReadTfRecords(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read '" + path + "'");
  std::vector<std::string> payloads;
  while (true) {
    char header[8];
    if (!in.read(header, 8)) break;
    std::uint32_t header_crc = 0, payload_crc = 0;
    in.read(reinterpret_cast<char*>(&header_crc), 4);
    if (!in || header_crc != MaskedCrc32c(header, 8)) throw std::runtime_error("'" + path + "': bad length CRC");
    std::uint64_t length = 0;
    std::memcpy(&length, header, 8);
    std::string payload(length, '\0');
    in.read(payload.data(), static_cast<std::streamsize>(length));
    in.read(reinterpret_cast<char*>(&payload_crc), 4);
    if (!in || payload_crc != MaskedCrc32c(payload.data(), payload.size())) {
      throw std::runtime_error("'" + path + "': bad payload CRC");
    }
    payloads.push_back(std::move(payload));
  }
  return payloads;
}

}  // namespace sam::learner
