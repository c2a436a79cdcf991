// Printable sheets of a station's tags at their exact physical size: every corner, robot and cube
// tag of a tag layout with a label, laid out on pages, with a 100 mm scale bar to check the print.
#pragma once

#include <opencv2/core.hpp>

#include <string>
#include <vector>

#include "robot_bridge/vision/tag_family.h"
#include "robot_bridge/vision/tag_layout.h"

namespace sam::bridge {

struct TagSheetItem {
  int id = 0;
  double size_m = 0.0;  // the black square's edge
  std::string label;    // lines separated by '\n'
};

// Corners first (with their room positions), then the robot, then the cubes.
std::vector<TagSheetItem> TagSheetItems(const TagLayout& layout);

struct SheetSpec {
  double dots_per_inch = 300.0;
  double page_width_m = 0.210;  // A4
  double page_height_m = 0.297;
  double margin_m = 0.010;
};

// One CV_8UC1 image per page, page_size x dpi pixels. A tag's black square measures its size to
// within one pixel (0.085 mm at 300 dpi). Throws ConfigError when a tag does not fit a page
// or the spec is impossible.
std::vector<cv::Mat> RenderTagSheets(const std::vector<TagSheetItem>& items, const TagFamily& family,
                                     const SheetSpec& spec);

}  // namespace sam::bridge
