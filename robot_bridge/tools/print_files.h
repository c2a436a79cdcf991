// Files that keep an image's physical size: a PNG with its resolution recorded (pHYs), and a PDF
// written here from scratch with one page per image, each page exactly the image's size at the dpi.
#pragma once

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace sam::bridge {

// PNG bytes of `image` with a pHYs chunk saying `dots_per_inch`.
std::string PngWithResolution(const cv::Mat& image, double dots_per_inch);

// A PDF of CV_8UC1 pages (grey, Flate-compressed), page i measuring pages[i] / dots_per_inch inches.
std::string ImagePagesPdf(const std::vector<cv::Mat>& gray_pages, double dots_per_inch);

}  // namespace sam::bridge
