#include "robot_bridge/tools/tag_sheet.h"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>

#include "robot_bridge/config/config_error.h"
#include "server/sim/text_values.h"

namespace sam::bridge {
namespace {

constexpr double kMetresPerInch = 0.0254;
constexpr double kLabelHeight_m = 0.003;
constexpr double kGap_m = 0.006;
constexpr double kScaleBar_m = 0.100;

std::string Millimetres(double metres) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.1f mm", metres * 1000);
  return text;
}

}  // namespace

std::vector<TagSheetItem> TagSheetItems(const TagLayout& layout) {
  std::vector<TagSheetItem> items;
  char text[160];
  for (const CornerTag& corner : layout.corners) {
    std::snprintf(text, sizeof(text), "corner %d  %s\nx %.3f y %.3f m, top %+.0f deg from +y", corner.id,
                  Millimetres(corner.size_m).c_str(), corner.center_m.x_m, corner.center_m.y_m,
                  corner.rotation_rad * 180 / 3.14159265358979);
    items.push_back({corner.id, corner.size_m, text});
  }
  std::snprintf(text, sizeof(text), "robot %d  %s", layout.robot.id, Millimetres(layout.robot.size_m).c_str());
  items.push_back({layout.robot.id, layout.robot.size_m, text});
  for (int id : layout.cubes.ids) {
    std::snprintf(text, sizeof(text), "cube %d  %s", id, Millimetres(layout.cubes.size_m).c_str());
    items.push_back({id, layout.cubes.size_m, text});
  }
  return items;
}

std::vector<cv::Mat> RenderTagSheets(const std::vector<TagSheetItem>& items, const TagFamily& family,
                                     const SheetSpec& spec) {
  if (!(spec.dots_per_inch >= 72 && spec.dots_per_inch <= 1200)) {
    throw ConfigError("tag sheet dpi must be in [72, 1200], got " + sim::FormatDoubleText(spec.dots_per_inch));
  }
  const double px_per_m = spec.dots_per_inch / kMetresPerInch;
  auto px = [&](double metres) { return static_cast<int>(std::lround(metres * px_per_m)); };
  const cv::Size page_size(px(spec.page_width_m), px(spec.page_height_m));
  const int margin = px(spec.margin_m), gap = px(kGap_m), label = px(kLabelHeight_m);
  const int scale_bar_band = label + gap + px(0.002);
  const double font_scale = cv::getFontScaleFromHeight(cv::FONT_HERSHEY_SIMPLEX, label, 1);
  const int font_thickness = std::max(1, label / 12);

  std::vector<cv::Mat> pages;
  cv::Mat page;
  int x = 0, y = 0, row_height = 0;
  auto new_page = [&] {
    page = cv::Mat(page_size, CV_8UC1, cv::Scalar(255));
    pages.push_back(page);
    const int bar_y = page_size.height - margin - px(0.002);
    cv::rectangle(page, cv::Rect(margin, bar_y, px(kScaleBar_m), px(0.001)), cv::Scalar(0), cv::FILLED);
    cv::putText(page, "100 mm: check the print scale", {margin, bar_y - label / 2}, cv::FONT_HERSHEY_SIMPLEX,
                font_scale, cv::Scalar(0), font_thickness, cv::LINE_AA);
    x = margin, y = margin, row_height = 0;
  };
  new_page();
  for (const TagSheetItem& item : items) {
    // The printed pattern includes the family's white border around the black square.
    const double bit_px = item.size_m * px_per_m / family.width_at_border_bits();
    const int pattern = static_cast<int>(std::lround(bit_px * family.total_width_bits()));
    std::vector<std::string> lines;
    for (std::size_t start = 0; start <= item.label.size();) {
      const std::size_t end = std::min(item.label.find('\n', start), item.label.size());
      lines.push_back(item.label.substr(start, end - start));
      start = end + 1;
    }
    int width = pattern;
    for (const std::string& line : lines) {
      width =
          std::max(width, cv::getTextSize(line, cv::FONT_HERSHEY_SIMPLEX, font_scale, font_thickness, nullptr).width);
    }
    const int line_step = label * 3 / 2;
    const int height = pattern + gap / 2 + label + line_step * static_cast<int>(lines.size() - 1);
    if (width > page_size.width - 2 * margin || height > page_size.height - 2 * margin - scale_bar_band) {
      throw ConfigError("tag " + std::to_string(item.id) + " (" + Millimetres(item.size_m) +
                        ") does not fit a page of " + Millimetres(spec.page_width_m) + " x " +
                        Millimetres(spec.page_height_m) + " with its label and margins");
    }
    if (x + width > page_size.width - margin) {
      x = margin;
      y += row_height + gap;
      row_height = 0;
    }
    if (y + height > page_size.height - margin - scale_bar_band) new_page();
    cv::Mat tag;
    cv::resize(family.TagImage(item.id), tag, cv::Size(pattern, pattern), 0, 0, cv::INTER_NEAREST);
    tag.copyTo(page(cv::Rect(x, y, pattern, pattern)));
    // A thin grey outline outside the white border shows where to cut.
    cv::rectangle(page, cv::Rect(x - 1, y - 1, pattern + 2, pattern + 2), cv::Scalar(190), 1);
    for (std::size_t i = 0; i < lines.size(); ++i) {
      cv::putText(page, lines[i], {x, y + pattern + gap / 2 + label + line_step * static_cast<int>(i)},
                  cv::FONT_HERSHEY_SIMPLEX, font_scale, cv::Scalar(0), font_thickness, cv::LINE_AA);
    }
    x += width + gap;
    row_height = std::max(row_height, height);
  }
  return pages;
}

}  // namespace sam::bridge
