#include "robot_bridge/tools/print_files.h"

#include <zlib.h>
#include <opencv2/imgcodecs.hpp>

#include <cassert>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace sam::bridge {
namespace {

void AppendBigEndian32(std::string& out, std::uint32_t value) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<char>((value >> shift) & 0xff));
}

std::string Deflate(const cv::Mat& gray) {
  assert(gray.type() == CV_8UC1 && gray.isContinuous());
  uLongf size = compressBound(static_cast<uLong>(gray.total()));
  std::string out(size, '\0');
  const int status =
      compress2(reinterpret_cast<Bytef*>(out.data()), &size, gray.data, static_cast<uLong>(gray.total()), 9);
  if (status != Z_OK) throw std::runtime_error("zlib compress2 failed with status " + std::to_string(status));
  out.resize(size);
  return out;
}

std::string Number(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.4f", value);
  return text;
}

}  // namespace

std::string PngWithResolution(const cv::Mat& image, double dots_per_inch) {
  std::vector<unsigned char> encoded;
  if (!cv::imencode(".png", image, encoded)) throw std::runtime_error("PNG encoding failed");
  // Signature (8 bytes), then IHDR (4 length + 4 type + 13 data + 4 CRC): pHYs goes right after.
  constexpr std::size_t kAfterHeader = 8 + 4 + 4 + 13 + 4;
  const auto pixels_per_metre = static_cast<std::uint32_t>(std::lround(dots_per_inch / 0.0254));
  std::string chunk;
  AppendBigEndian32(chunk, 9);
  std::string body = "pHYs";
  AppendBigEndian32(body, pixels_per_metre);
  AppendBigEndian32(body, pixels_per_metre);
  body.push_back(1);  // unit: metre
  chunk += body;
  AppendBigEndian32(chunk, static_cast<std::uint32_t>(
                               crc32(0, reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size()))));
  std::string png(encoded.begin(), encoded.end());
  png.insert(kAfterHeader, chunk);
  return png;
}

std::string ImagePagesPdf(const std::vector<cv::Mat>& gray_pages, double dots_per_inch) {
  std::string pdf = "%PDF-1.4\n%\xe2\xe3\xcf\xd3\n";
  std::vector<std::size_t> offsets;  // of objects 1..n
  auto begin_object = [&](std::size_t number) {
    if (offsets.size() < number) offsets.resize(number);
    offsets[number - 1] = pdf.size();
    pdf += std::to_string(number) + " 0 obj\n";
  };
  const std::size_t pages = gray_pages.size();
  // Objects: 1 catalog, 2 page tree, then for page i: 3+3i page, 4+3i contents, 5+3i image.
  begin_object(1);
  pdf += "<< /Type /Catalog /Pages 2 0 R >>\nendobj\n";
  begin_object(2);
  pdf += "<< /Type /Pages /Count " + std::to_string(pages) + " /Kids [";
  for (std::size_t i = 0; i < pages; ++i) pdf += " " + std::to_string(3 + 3 * i) + " 0 R";
  pdf += " ] >>\nendobj\n";
  for (std::size_t i = 0; i < pages; ++i) {
    const cv::Mat& page = gray_pages[i];
    const double width_pt = page.cols / dots_per_inch * 72.0, height_pt = page.rows / dots_per_inch * 72.0;
    const std::size_t page_object = 3 + 3 * i;
    begin_object(page_object);
    pdf += "<< /Type /Page /Parent 2 0 R /MediaBox [0 0 " + Number(width_pt) + " " + Number(height_pt) +
           "] /Resources << /XObject << /Im0 " + std::to_string(page_object + 2) + " 0 R >> >> /Contents " +
           std::to_string(page_object + 1) + " 0 R >>\nendobj\n";
    const std::string contents = "q " + Number(width_pt) + " 0 0 " + Number(height_pt) + " 0 0 cm /Im0 Do Q\n";
    begin_object(page_object + 1);
    pdf += "<< /Length " + std::to_string(contents.size()) + " >>\nstream\n" + contents + "endstream\nendobj\n";
    const cv::Mat continuous = page.isContinuous() ? page : page.clone();
    const std::string pixels = Deflate(continuous);
    begin_object(page_object + 2);
    pdf += "<< /Type /XObject /Subtype /Image /Width " + std::to_string(page.cols) + " /Height " +
           std::to_string(page.rows) +
           " /ColorSpace /DeviceGray /BitsPerComponent 8 /Interpolate false"
           " /Filter /FlateDecode /Length " +
           std::to_string(pixels.size()) + " >>\nstream\n";
    pdf += pixels;
    pdf += "\nendstream\nendobj\n";
  }
  const std::size_t xref = pdf.size();
  pdf += "xref\n0 " + std::to_string(offsets.size() + 1) + "\n0000000000 65535 f \n";
  for (std::size_t offset : offsets) {
    char line[24];
    std::snprintf(line, sizeof(line), "%010zu 00000 n \n", offset);
    pdf += line;
  }
  pdf += "trailer\n<< /Size " + std::to_string(offsets.size() + 1) + " /Root 1 0 R >>\nstartxref\n" +
         std::to_string(xref) + "\n%%EOF\n";
  return pdf;
}

}  // namespace sam::bridge
